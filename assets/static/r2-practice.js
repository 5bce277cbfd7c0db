// The practice pages check answers in the page, with no kernel and no network (book/practice/).
//
// Each answer field (.r2-answer) carries its Answer as JSON (data-answer, written by
// helpers.practice.pages). A number or vector is compared with the answer's tolerance; a formula is
// read with math.js (vendored in vendor/mathjs/, loaded only on a page that has answer fields) and
// evaluated at the answer's stored sample points. The rules and the feedback texts are those of
// helpers.practice.check, the Python checker of the practice notebook.
//
// Safety (math.js "Security" docs): the typed text is never run as code (no eval, no Function).
// Before any parser sees it, it must consist of the characters of a formula (letters, digits, _,
// spaces, . + - * / ^ ( ) ,), with at most MAX_DEPTH nested brackets and MAX_LENGTH characters. It
// is then parsed by a math.js instance whose import, createUnit, evaluate, parse, simplify,
// derivative, resolve, compile and reviver are disabled after the parser was taken; the tree must
// hold only numbers, allowed names, + - * / ^, unary minus and one-argument calls of sin, cos, ...;
// only then is it compiled and evaluated, with a scope (a Map) that holds only the answer's variables.
(function () {
  "use strict";
  var MAX_LENGTH = 2000, MAX_DEPTH = 30;
  var FUNCTIONS = ["sin", "cos", "tan", "asin", "acos", "atan", "sqrt", "exp", "log", "abs"];
  var OPERATORS = { add: 1, subtract: 1, multiply: 1, divide: 1, pow: 1, unaryMinus: 1, unaryPlus: 1 };
  var SHORTHAND = /^([cs])([1-9]+)$/;
  var ALLOWED_CHAR = /^[A-Za-z0-9_ .+\-*/^(),]$/;
  var TOKEN = /((?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|([A-Za-z_][A-Za-z0-9_]*)|(\*\*|[-+*/^(),])|(\s+)/g;
  var here = document.currentScript ? document.currentScript.src : window.location.href;
  var MATHJS_SRC = new URL("../vendor/mathjs/math.js", here).href;

  // ---------------------------------------------------------------------------------------------
  // Texts (as helpers.practice.check)
  // ---------------------------------------------------------------------------------------------
  function ReadError(verdict, message) { this.verdict = verdict; this.message = message; }

  function cannotRead(reason, position) {
    var where = position === undefined || position === null ? "" : " at character " + position;
    return new ReadError("cannot read", "cannot read this: " + reason + where);
  }

  function fmt(x) {
    if (x === 0) return "0";
    if (!isFinite(x)) return "undefined";
    var e = Math.floor(Math.log10(Math.abs(x)));
    if (e >= -4 && e < 6) {
      var t = x.toFixed(Math.max(0, 5 - e));
      if (t.indexOf(".") >= 0) t = t.replace(/0+$/, "").replace(/\.$/, "");
      return (t === "-0" || t === "") ? "0" : t;
    }
    var m = (x / Math.pow(10, e)).toFixed(5).replace(/0+$/, "").replace(/\.$/, "");
    return m + "e" + e;
  }

  function has(list, item) { return list.indexOf(item) >= 0; }

  function shorthandAngle(name, variables) {
    var m = SHORTHAND.exec(name);
    if (!m || has(variables, name)) return null;
    var joints = m[2].split(""), seen = {};
    for (var i = 0; i < joints.length; i++) {
      if (seen[joints[i]] || !has(variables, "q" + joints[i])) return null;
      seen[joints[i]] = true;
    }
    return { fn: m[1] === "c" ? Math.cos : Math.sin, joints: joints };
  }

  function shorthandExamples(variables) {
    var joints = variables.filter(function (v) { return /^q[1-9]$/.test(v); })
      .map(function (v) { return v.slice(1); }).sort();
    var names = joints.map(function (j) { return "c" + j; }).concat(joints.map(function (j) { return "s" + j; }));
    ["c", "s"].forEach(function (k) {
      for (var i = 0; i < joints.length; i++)
        for (var j = i + 1; j < joints.length; j++) names.push(k + joints[i] + joints[j]);
    });
    return names.filter(function (n) { return !has(variables, n); });
  }

  function allowedText(variables) {
    var parts = [];
    if (variables.length) parts.push(variables.join(", "));
    var short = shorthandExamples(variables);
    if (short.length) parts.push("the shorthands " + short.join(", "));
    parts.push("pi");
    parts.push("the functions " + FUNCTIONS.join(", "));
    if (!variables.length) parts.unshift("numbers");
    return parts.slice(0, -1).join(", ") + " and " + parts[parts.length - 1];
  }

  function unknownSymbol(name, variables) {
    return new ReadError("unknown symbol", "unknown symbol " + name + ": the answer may use " + allowedText(variables));
  }

  function isDigit(ch) { return ch >= "0" && ch <= "9"; }

  // ---------------------------------------------------------------------------------------------
  // Reading a formula
  // ---------------------------------------------------------------------------------------------
  function precheck(text, offset) {
    if (text.length > MAX_LENGTH) throw cannotRead("the answer is longer than " + MAX_LENGTH + " characters");
    var opened = [], i;  // positions of the brackets still open
    for (i = 0; i < text.length; i++) {
      var ch = text[i], pos = offset + i + 1;
      if (!ALLOWED_CHAR.test(ch)) throw cannotRead("'" + ch + "' is not part of a formula", pos);
      if (ch === "." && !((i > 0 && isDigit(text[i - 1])) || (i + 1 < text.length && isDigit(text[i + 1]))))
        throw cannotRead("'.' is only a decimal point", pos);
      if (ch === "(") {
        opened.push(pos);
        if (opened.length > MAX_DEPTH) throw cannotRead("more than " + MAX_DEPTH + " nested brackets", pos);
      } else if (ch === ")") {
        if (!opened.length) throw cannotRead("')' closes no bracket", pos);
        opened.pop();
      }
    }
    if (opened.length) throw cannotRead("a bracket is not closed", opened[0]);
    var previous = null, m;
    TOKEN.lastIndex = 0;
    while ((m = TOKEN.exec(text)) !== null) {
      if (m[4]) continue;
      var kind = m[1] ? "number" : m[2] ? "name" : "op", tok = m[0];
      if (previous) {
        var endsOperand = previous.kind !== "op" || previous.text === ")";
        var startsOperand = kind !== "op" || tok === "(";
        if (endsOperand && startsOperand && !(previous.kind === "name" && tok === "(")) {
          if (previous.kind === "name" && has(FUNCTIONS, previous.text))
            throw cannotRead(previous.text + " needs its argument in brackets", offset + m.index + 1);
          throw cannotRead("a '*' is missing", offset + m.index + 1);
        }
      }
      previous = { kind: kind, text: tok };
    }
  }

  function validate(node, variables, depth) {
    if (depth > 4 * MAX_DEPTH) throw cannotRead("the formula is nested too deeply");
    switch (node.type) {
      case "ConstantNode":
        // math.js reads Infinity, NaN, true, null ... as constants: to the student they are names
        if (typeof node.value !== "number" || !isFinite(node.value)) throw unknownSymbol(String(node.value), variables);
        return;
      case "SymbolNode":
        if (has(variables, node.name) || node.name === "pi" || shorthandAngle(node.name, variables)) return;
        if (has(FUNCTIONS, node.name)) throw cannotRead(node.name + " needs its argument in brackets");
        throw unknownSymbol(node.name, variables);
      case "ParenthesisNode":
        return validate(node.content, variables, depth + 1);
      case "OperatorNode":
        if (!Object.prototype.hasOwnProperty.call(OPERATORS, node.fn) || node.implicit)
          throw cannotRead("'" + node.op + "' is not part of a formula");
        for (var i = 0; i < node.args.length; i++) validate(node.args[i], variables, depth + 1);
        return;
      case "FunctionNode":
        var fn = node.fn;
        if (!fn || fn.type !== "SymbolNode") throw cannotRead("only a function name can be called");
        if (!has(FUNCTIONS, fn.name)) {
          if (has(variables, fn.name) || fn.name === "pi" || shorthandAngle(fn.name, variables))
            throw cannotRead(fn.name + " is not a function: write * after it");
          throw unknownSymbol(fn.name, variables);
        }
        if (node.args.length !== 1) throw cannotRead(fn.name + " takes one argument");
        return validate(node.args[0], variables, depth + 1);
      default:
        throw cannotRead("this is not part of a formula");
    }
  }

  function symbolsOf(node, out) {
    if (node.type === "SymbolNode") out[node.name] = true;
    if (node.type === "FunctionNode") { node.args.forEach(function (a) { symbolsOf(a, out); }); return out; }
    if (node.content) symbolsOf(node.content, out);
    if (node.args) node.args.forEach(function (a) { symbolsOf(a, out); });
    return out;
  }

  var engine = null;  // { parse } once math.js has loaded

  function makeEngine(mathjs) {
    var math = mathjs.create(mathjs.all, { number: "number", predictable: true });
    var parse = math.parse;
    var disabled = function (name) { return function () { throw new Error("Function " + name + " is disabled"); }; };
    var off = {};
    ["import", "createUnit", "reviver", "evaluate", "parse", "simplify", "derivative", "resolve", "compile"]
      .forEach(function (name) { off[name] = disabled(name); });
    math.import(off, { override: true });
    // one parse, compile and evaluation now, so that the reader's first check is as fast as the next
    parse("sin(x)^2 + cos(x) * sqrt(2) / exp(1) - abs(-x)").compile().evaluate(new Map([["x", 0.5]]));
    return { parse: parse };
  }

  function read(text, variables, offset) {
    offset = offset || 0;
    if (typeof text !== "string") throw cannotRead("expected text");
    if (!text.trim()) throw cannotRead("the answer is empty");
    precheck(text, offset);
    var source = text.replace(/\*\*/g, " ^"), node;
    try {
      node = engine.parse(source);
    } catch (err) {
      if (/^Unexpected end/.test(String(err && err.message)))
        throw cannotRead("the formula ends too early", offset + text.replace(/\s+$/, "").length + 1);
      var at = err && typeof err.char === "number" ? offset + err.char : null;
      throw cannotRead("this is not a formula here", at);
    }
    validate(node, variables, 0);
    var used = Object.keys(symbolsOf(node, {}));
    var compiled = node.compile();
    return function value(point) {
      var scope = new Map();
      variables.forEach(function (v) { if (point && typeof point[v] === "number") scope.set(v, point[v]); });
      used.forEach(function (name) {
        var short = has(variables, name) ? null : shorthandAngle(name, variables);
        if (short) {
          var angle = 0;
          short.joints.forEach(function (j) { angle += point["q" + j]; });
          scope.set(name, short.fn(angle));
        }
      });
      var x;
      try { x = compiled.evaluate(scope); } catch (err) { return NaN; }
      return typeof x === "number" && isFinite(x) ? x : NaN;
    };
  }

  function topLevel(text) {
    var depth = 0, out = "";
    for (var i = 0; i < text.length; i++) {
      var ch = text[i];
      if (ch === "(" || ch === "[") depth += 1;
      else if (ch === ")" || ch === "]") depth -= 1;
      else if (depth === 0) out += ch;
    }
    return out;
  }

  function splitEntries(text) {
    var stripped = text.trim(), start = text.length - text.replace(/^\s+/, "").length;
    if (stripped.length >= 2) {
      var pair = stripped[0] + stripped[stripped.length - 1];
      if ((pair === "[]" || pair === "()") && (stripped[0] === "[" || topLevel(stripped.slice(1, -1)).indexOf(",") >= 0)) {
        stripped = stripped.slice(1, -1);
        start += 1;
      }
    }
    var entries = [], depth = 0, begin = 0;
    for (var i = 0; i < stripped.length; i++) {
      var ch = stripped[i];
      if (ch === "(" || ch === "[") depth += 1;
      else if (ch === ")" || ch === "]") depth -= 1;
      else if (ch === "," && depth === 0) { entries.push([stripped.slice(begin, i), start + begin]); begin = i + 1; }
    }
    entries.push([stripped.slice(begin), start + begin]);
    return entries;
  }

  function within(x, v, rtol, atol) { return isFinite(x) && Math.abs(x - v) <= atol + rtol * Math.abs(v); }

  // The feedback on `text` typed as `answer` (an Answer's JSON): {verdict, message}. Never throws.
  function check(answer, text) {
    try {
      if (typeof text === "string" && text.length > MAX_LENGTH)
        throw cannotRead("the answer is longer than " + MAX_LENGTH + " characters");
      if (answer.kind === "number") {
        if (within(read(text, [])(), answer.value, answer.rtol, answer.atol)) return { verdict: "correct", message: "correct" };
        return { verdict: "not correct", message: "not correct: outside the tolerance of the answer" };
      }
      if (answer.kind === "vector") {
        var entries = splitEntries(String(text)), expected = answer.value;
        var values = entries.map(function (e, i) {
          if (!e[0].trim()) throw cannotRead("entry " + (i + 1) + " is empty", e[1] + 1);
          return read(e[0], [], e[1])();
        });
        if (values.length !== expected.length)
          return { verdict: "not correct", message: "not correct: the answer has " + expected.length + " entries, you gave " + values.length };
        for (var i = 0; i < values.length; i++)
          if (!within(values[i], expected[i], answer.rtol, answer.atol))
            return { verdict: "not correct", message: "not correct: entry " + (i + 1) + " is outside the tolerance of the answer" };
        return { verdict: "correct", message: "correct" };
      }
      var value = read(text, answer.variables || []);
      for (var k = 0; k < answer.points.length; k++) {
        var point = answer.points[k], x = value(point), v = answer.values[k];
        if (!within(x, v, answer.rtol, answer.atol)) {
          var at = Object.keys(point).map(function (n) { return n + " = " + fmt(point[n]); }).join(", ");
          var got = isFinite(x) ? "is " + fmt(x) : "has no finite value";
          return { verdict: "not correct", message: "not correct: at " + at + " your answer " + got + " and the correct value is " + fmt(v) };
        }
      }
      return { verdict: "correct", message: "correct" };
    } catch (err) {
      if (err instanceof ReadError) return { verdict: err.verdict, message: err.message };
      // Anything else (a RangeError of a parser, say) is still only "cannot read", never a page error.
      return { verdict: "cannot read", message: "cannot read this: this is not a formula" };
    }
  }

  // ---------------------------------------------------------------------------------------------
  // The fields
  // ---------------------------------------------------------------------------------------------
  var CLASSES = { "correct": "r2-correct", "not correct": "r2-wrong", "cannot read": "r2-unread", "unknown symbol": "r2-unread" };

  function show(field, result, ms) {
    var out = field.querySelector(".r2-answer-feedback");
    out.textContent = result.message;
    field.classList.remove("r2-correct", "r2-wrong", "r2-unread");
    if (CLASSES[result.verdict]) field.classList.add(CLASSES[result.verdict]);
    field.setAttribute("data-verdict", result.verdict);
    if (ms !== undefined) field.setAttribute("data-check-ms", ms.toFixed(3));
  }

  function checkField(field) {
    var input = field.querySelector(".r2-answer-input");
    if (!engine) {
      field.setAttribute("data-pending", "1");
      show(field, { verdict: "", message: "loading the checker\u2026" });
      return;
    }
    var answer;
    try { answer = JSON.parse(field.getAttribute("data-answer")); } catch (err) {
      show(field, { verdict: "cannot read", message: "this field has no answer stored" });
      return;
    }
    var t0 = performance.now();
    var result = check(answer, input.value);
    show(field, result, performance.now() - t0);
  }

  function bind(field) {
    var input = field.querySelector(".r2-answer-input"), button = field.querySelector(".r2-answer-check");
    input.addEventListener("keydown", function (ev) {
      if (ev.key === "Enter") { ev.preventDefault(); checkField(field); }
    });
    button.addEventListener("click", function () { checkField(field); });
  }

  function loadMath(done) {
    // math.js is a UMD bundle: with require.js on the page it would register as an anonymous AMD
    // module instead of setting window.math, so `define` is hidden while it loads.
    var savedDefine = window.define, script = document.createElement("script");
    window.define = undefined;
    script.src = MATHJS_SRC;
    script.onload = function () {
      window.define = savedDefine;
      var mathjs = window.math;
      try { delete window.math; } catch (err) { window.math = undefined; }
      done(mathjs || null);
    };
    script.onerror = function () { window.define = savedDefine; done(null); };
    document.head.appendChild(script);
  }

  function start() {
    var fields = [].slice.call(document.querySelectorAll(".r2-answer[data-answer]"));
    if (!fields.length) return;
    fields.forEach(bind);
    loadMath(function (mathjs) {
      if (!mathjs) {
        fields.forEach(function (f) { show(f, { verdict: "", message: "the checker could not load (vendor/mathjs/math.js is missing)" }); });
        return;
      }
      engine = makeEngine(mathjs);
      document.documentElement.setAttribute("data-r2-practice", "ready");
      fields.forEach(function (f) { if (f.getAttribute("data-pending")) { f.removeAttribute("data-pending"); checkField(f); } });
    });
  }

  // For the tests and the curious: the same check, on any Answer JSON and text.
  window.r2Practice = { check: function (answer, text) { return engine ? check(answer, text) : null; }, fmt: fmt };

  // The sidebar's toggle of a part with nested pages (the Practice part) is a <summary> holding only an
  // icon: it gets the accessible name "pages of <its entry>", on every page (the sidebar is everywhere).
  function nameToggles() {
    document.querySelectorAll(".bd-sidenav summary").forEach(function (summary) {
      if (summary.textContent.trim() || summary.getAttribute("aria-label")) return;
      var entry = summary.parentElement && summary.parentElement.parentElement
        ? summary.parentElement.parentElement.querySelector(":scope > a") : null;
      summary.setAttribute("aria-label", "pages of " + (entry ? entry.textContent.trim() : "this section"));
    });
  }

  function ready() { nameToggles(); start(); }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", ready);
  else ready();
})();
