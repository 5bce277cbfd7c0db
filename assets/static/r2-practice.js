// The practice pages check answers in the page, with no kernel and no network (book/practice/).
//
// Each answer field (.r2-answer) carries its Answer as JSON (data-answer, written by
// helpers.practice.pages: the sample points and values, never the correct expression's text). A number
// or vector is compared with the answer's tolerance; a formula is read with math.js (vendored in
// vendor/mathjs/, loaded only on a page that has answer fields) and evaluated at the answer's stored
// sample points. The rules and the feedback texts are those of helpers.practice.check, the Python
// checker of the practice notebook; tests/browser/test_practice.py compares the two on every field.
//
// Reading (as helpers.practice.check): math.js's own precedences, implicit products included (2q2,
// q2 qd1, m3(d_c3 - q3)^2, 1/2x = (1/2)x); a variable followed by ( is a product with the bracket;
// spellings m_2 = m2, dc3 = d_c3, dq1 = q1dot = qd1; vectors in ( ) or [ ] separated by commas,
// semicolons or spaces; matrices row by row, [[a, b], [c, d]] or a b; c d; a trailing unit that is
// the answer's. Tolerance: a plain number (decimal or integer) is judged entry by entry on its own
// digits: correct within 1.1 units of the value's 4th significant digit, or of its own last digit when
// more are typed; an entry that is exactly 0 within the answer's atol (its zero tolerance); fewer than
// 4 digits that round right get "give at least 4 significant digits". Decimals of >= 3 digits inside a
// formula set its slack. A wrong answer is matched with the answer's stored mistakes, then the generic ones.
//
// Safety (math.js "Security" docs): the typed text is never run as code (no eval, no Function).
// Before any parser sees it, it must consist of the characters of a formula (letters, digits, _,
// spaces, . + - * / ^ ( ) ,), with at most MAX_DEPTH nested brackets and MAX_LENGTH characters. It
// is then parsed by a math.js instance whose import, createUnit, evaluate, parse, simplify,
// derivative, resolve, compile and reviver are disabled after the parser was taken; the tree is
// turned into this file's own small tree (numbers, allowed names, + - * / ^, unary minus and
// one-argument calls of sin, cos, ...), refusing anything else, and only that tree is evaluated, by
// the plain recursion of `value` below, with the answer's variables.
//
// Progress: what was typed in each field and its verdict are kept in localStorage under
// "r2-practice:<page>" (the page's data-r2-page), restored on load and checked again; the Practice
// index counts the solved exercises of each kind from the same keys. Nothing is sent anywhere.
(function () {
  "use strict";
  var MAX_LENGTH = 2000, MAX_DEPTH = 30, MIN_DIGITS = 3, DIGITS = 4, MARGIN_TENTHS = 11;
  var FUNCTIONS = ["sin", "cos", "tan", "asin", "acos", "atan", "sqrt", "exp", "log", "abs"];
  var MATH_FUNCTIONS = { sin: Math.sin, cos: Math.cos, tan: Math.tan, asin: Math.asin, acos: Math.acos,
    atan: Math.atan, sqrt: Math.sqrt, exp: Math.exp, log: Math.log, abs: Math.abs };
  var MATHJS_WORDS = ["mod", "to", "in", "and", "or", "xor", "not"];
  var MATHJS_CONSTANTS = ["true", "false", "null", "undefined", "NaN", "Infinity"];
  var SHORTHAND = /^([cs])([1-9]+)$/;
  var ALLOWED_CHAR = /^[A-Za-z0-9_ .+\-*/^(),]$/;
  var TOKEN = /((?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|([A-Za-z_][A-Za-z0-9_]*)|(\*\*|[-+*/^(),])|(\s+)/g;
  var NUMBER = /^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$/;
  var UNITS = ["N m s", "N m/rad", "N m", "N s", "kg m^2", "kg m", "kg", "rad/s^2", "rad/s", "rad", "m/s^2",
    "m/s", "m", "N", "J", "W", "1/rad", "s", "deg"];
  var here = document.currentScript ? document.currentScript.src : window.location.href;
  var MATHJS_SRC = new URL("../vendor/mathjs/math.js", here).href;

  // ---------------------------------------------------------------------------------------------
  // Texts (as helpers.practice.check)
  // ---------------------------------------------------------------------------------------------
  function ReadError(verdict, message, mistake) { this.verdict = verdict; this.message = message; this.mistake = mistake || ""; }

  function cannotRead(reason, position, mistake) {
    var where = position === undefined || position === null ? "" : " at character " + position;
    return new ReadError("cannot read", "cannot read this: " + reason + where, mistake);
  }

  function feedback(verdict, message, mistake) { return { verdict: verdict, message: message, mistake: mistake || "" }; }

  function fmt(x, digits) {
    digits = digits || 6;
    if (x === 0) return "0";
    if (!isFinite(x)) return "undefined";
    var e = Math.floor(Math.log10(Math.abs(x)));
    if (e >= -4 && e < 6) {
      var t = x.toFixed(Math.max(0, digits - 1 - e));
      if (t.indexOf(".") >= 0) t = t.replace(/0+$/, "").replace(/\.$/, "");
      return (t === "-0" || t === "") ? "0" : t;
    }
    var m = (x / Math.pow(10, e)).toFixed(digits - 1).replace(/0+$/, "").replace(/\.$/, "");
    return m + "e" + e;
  }

  function fmtPair(x, v) {
    for (var d = 6; d < 18; d++) {
      var a = fmt(x, d), b = fmt(v, d);
      if (a !== b) return [a, b];
    }
    return [fmt(x, 17), fmt(v, 17)];
  }

  function has(list, item) { return list.indexOf(item) >= 0; }

  function shorthandJoints(name, variables) {
    var m = SHORTHAND.exec(name);
    if (!m || has(variables, name)) return null;
    var joints = m[2].split(""), seen = {};
    for (var i = 0; i < joints.length; i++) {
      if (seen[joints[i]] || !has(variables, "q" + joints[i])) return null;
      seen[joints[i]] = true;
    }
    return { fn: m[1], joints: joints.map(function (j) { return "q" + j; }) };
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

  function spellingKey(name) {
    var key = name.replace(/_/g, ""), m = /^dq(\d+)$/.exec(key) || /^q(\d+)dot$/.exec(key);
    return m ? "qd" + m[1] : key;
  }

  function resolve(name, variables) {
    if (has(variables, name) || name === "pi" || shorthandJoints(name, variables)) return name;
    var key = spellingKey(name);
    var same = variables.filter(function (v) { return spellingKey(v) === key; });
    if (same.length === 1) return same[0];
    if (!same.length && shorthandJoints(key, variables)) return key;
    return null;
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
      var ch = text[i], pos = offset + i + 1, after = text[i + 1];
      if (!ALLOWED_CHAR.test(ch)) throw cannotRead("'" + ch + "' is not part of a formula", pos);
      if (ch === "." && (!((i > 0 && isDigit(text[i - 1])) || (i + 1 < text.length && isDigit(after)))
                         || after === "*" || after === "/" || after === "^"))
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
    var comma = /\d,\d/.exec(text);
    if (comma) throw cannotRead("use a decimal point (0.5, not 0,5)", offset + comma.index + 2, "decimal_comma");
    var previous = null, covered = 0, m;
    TOKEN.lastIndex = 0;
    while ((m = TOKEN.exec(text)) !== null) {
      // a '.' that belongs to no number (q2.5 is q2 and .5, q2. is not)
      if (m.index !== covered) throw cannotRead("'.' is only a decimal point", offset + covered + 1);
      covered = m.index + m[0].length;
      if (m[4]) continue;
      var kind = m[1] ? "number" : m[2] ? "name" : "op", tok = m[0];
      if (kind === "number" && /e/i.test(tok) && text[covered] === ".")
        throw cannotRead("'.' is only a decimal point", offset + covered + 1);
      if (kind === "name" && has(MATHJS_WORDS, tok)) throw cannotRead("'" + tok + "' is not part of a formula", offset + m.index + 1);
      if (kind === "number" && /^[eE][+-]/.test(text.slice(m.index + tok.length, m.index + tok.length + 2)))
        throw cannotRead("a digit is missing after the exponent", offset + m.index + tok.length + 1);
      if (previous && previous.kind === "name" && has(FUNCTIONS, previous.text) && tok !== "(")
        throw cannotRead(previous.text + " needs its argument in brackets", offset + m.index + 1);
      previous = { kind: kind, text: tok };
    }
    if (covered !== text.length) throw cannotRead("'.' is only a decimal point", offset + covered + 1);
  }

  // A plain number as typed: its significant digits and the exponent of its last one (an integer's
  // trailing zeros are not significant), as helpers.grading.check.literal_digits.
  function literalDigits(literal) {
    var lower = literal.toLowerCase().replace(/^[+-]/, ""), parts = lower.split("e");
    var mantissa = parts[0], exponent = parts.length > 1 ? parseInt(parts[1], 10) : 0;
    var dot = mantissa.indexOf("."), whole = dot >= 0 ? mantissa.slice(0, dot) : mantissa;
    var decimals = dot >= 0 ? mantissa.slice(dot + 1) : "";
    var digits = (whole + decimals).replace(/^0+/, ""), place = exponent - decimals.length;
    if (dot < 0 && digits) {
      var stripped = digits.replace(/0+$/, "");
      place += digits.length - stripped.length;
      digits = stripped;
    }
    return { digits: digits.length, place: place };
  }

  // The decimal exponent of x's shortest round-trip digits (as Python's Decimal(repr(x)).adjusted()).
  function decimalExponent(x) { return parseInt(Math.abs(x).toExponential().split("e")[1], 10); }

  // 1.1 units of the digit 10^exponent, parsed from its decimal text (the same float as in Python).
  function digitTolerance(exponent) { return Number(MARGIN_TENTHS + "e" + (exponent - 1)); }

  // The tolerance of a plain number typed for v (helpers.grading.answer.tolerance).
  function tolerance(v, atol, place) {
    if (v === 0) return atol;
    var own = decimalExponent(v) - DIGITS + 1;
    if (place === undefined) return digitTolerance(own);
    return digitTolerance(Math.min(own, Math.max(place, own - 8, -12)));  // never finer than stored values
  }

  function significant(literal) {
    var lower = literal.toLowerCase().replace(/^[+-]/, ""), parts = lower.split("e");
    var mantissa = parts[0], exponent = parts.length > 1 ? parseInt(parts[1], 10) : 0;
    var dot = mantissa.indexOf("."), whole = dot >= 0 ? mantissa.slice(0, dot) : mantissa;
    var decimals = dot >= 0 ? mantissa.slice(dot + 1) : "";
    var digits = (whole + decimals).replace(/^0+/, "");
    return { digits: digits.length, unit: Math.pow(10, exponent - decimals.length) };
  }

  // The literals that math.js turns into ConstantNodes, in the order of the text (= of the tree).
  function constantTokens(text) {
    var out = [], m;
    TOKEN.lastIndex = 0;
    while ((m = TOKEN.exec(text)) !== null) {
      if (m[1]) out.push({ number: true, text: m[1] });
      else if (m[2] && has(MATHJS_CONSTANTS, m[2])) out.push({ number: false, text: m[2] });
    }
    return out;
  }

  // math.js's tree -> this file's tree (as helpers.practice.check._tree): ["num", value, unit or 0],
  // ["var", name], ["pi"], ["short", "c"|"s", joints], ["neg", a], ["bin", op, a, b], ["fn", name, a].
  var BINARY = { add: "+", subtract: "-", multiply: "*", divide: "/", pow: "^" };

  function toTree(node, variables, literals, depth) {
    if (depth > 4 * MAX_DEPTH) throw cannotRead("the formula is nested too deeply");
    switch (node.type) {
      case "ConstantNode":
        var lit = literals.shift();
        if (!lit || !lit.number) throw unknownSymbol(lit ? lit.text : String(node.value), variables);
        var value = parseFloat(lit.text);
        if (typeof node.value !== "number" || !isFinite(value) || value > 1e300) throw cannotRead("this number is too large");
        var sig = significant(lit.text);
        return ["num", value, lit.text.indexOf(".") >= 0 && sig.digits >= MIN_DIGITS ? sig.unit : 0];
      case "ParenthesisNode":
        return toTree(node.content, variables, literals, depth + 1);
      case "SymbolNode":
        return symbol(node.name, variables);
      case "OperatorNode":
        if (node.fn === "unaryMinus") return ["neg", toTree(node.args[0], variables, literals, depth + 1)];
        if (node.fn === "unaryPlus") return toTree(node.args[0], variables, literals, depth + 1);
        if (!Object.prototype.hasOwnProperty.call(BINARY, node.fn) || node.args.length !== 2)
          throw cannotRead("'" + node.op + "' is not part of a formula");
        var base = node.args[0];
        if (node.fn === "pow" && base.type === "FunctionNode" && base.fn && base.fn.type === "SymbolNode"
            && !has(FUNCTIONS, base.fn.name)) {
          // m3(x)^2: the power is the bracket's, m3 * x^2
          var pair = callProduct(base, variables, literals, depth);
          return ["bin", "*", pair[0], ["bin", "^", pair[1], toTree(node.args[1], variables, literals, depth + 1)]];
        }
        var left = toTree(base, variables, literals, depth + 1);
        return ["bin", BINARY[node.fn], left, toTree(node.args[1], variables, literals, depth + 1)];
      case "FunctionNode":
        var fn = node.fn;
        if (!fn || fn.type !== "SymbolNode") throw cannotRead("only a function name can be called");
        if (has(FUNCTIONS, fn.name)) {
          if (node.args.length !== 1) throw cannotRead(fn.name + " takes one argument");
          return ["fn", fn.name, toTree(node.args[0], variables, literals, depth + 1)];
        }
        var product = callProduct(node, variables, literals, depth);
        return ["bin", "*", product[0], product[1]];
      default:
        throw cannotRead("this is not part of a formula");
    }
  }

  function callProduct(node, variables, literals, depth) {
    var head = symbol(node.fn.name, variables);
    if (!node.args.length) throw cannotRead("empty brackets");
    if (node.args.length !== 1) throw cannotRead("a ',' separates the entries of a vector only");
    return [head, toTree(node.args[0], variables, literals, depth + 1)];
  }

  function symbol(name, variables) {
    if (has(FUNCTIONS, name)) throw cannotRead(name + " needs its argument in brackets");
    var target = resolve(name, variables);
    if (target === null) throw unknownSymbol(name, variables);
    if (target === "pi") return ["pi"];
    if (has(variables, target)) return ["var", target];
    var short = shorthandJoints(target, variables);
    return ["short", short.fn, short.joints];
  }

  function pow(a, b) { return a < 0 && !Number.isInteger(b) ? NaN : Math.pow(a, b); }

  function value(node, env, bump) {
    switch (node[0]) {
      case "num": return node === bump.node ? node[1] + bump.delta : node[1];
      case "var": return env[node[1]];
      case "pi": return Math.PI;
      case "short":
        var angle = 0;
        node[2].forEach(function (q) { angle += env[q]; });
        return node[1] === "c" ? Math.cos(angle) : Math.sin(angle);
      case "neg": return -value(node[1], env, bump);
      case "fn": return MATH_FUNCTIONS[node[1]](value(node[2], env, bump));
    }
    var a = value(node[2], env, bump), b = value(node[3], env, bump);
    switch (node[1]) {
      case "+": return a + b;
      case "-": return a - b;
      case "*": return a * b;
      case "/": return a / b;
    }
    return pow(a, b);
  }

  function decimalsOf(node, out) {
    if (node[0] === "num") { if (node[2] > 0) out.push(node); return out; }
    for (var i = 1; i < node.length; i++) if (Array.isArray(node[i]) && typeof node[i][0] === "string") decimalsOf(node[i], out);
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
    // one parse and evaluation now, so that the reader's first check is as fast as the next
    formulaOf(parse, "sin(x)^2 + 2cos(x) * sqrt(2) / exp(1) - abs(-x)", ["x"], 0).value({ x: 0.5 });
    return { parse: parse };
  }

  function formulaOf(parse, text, variables, offset) {
    var source = text.replace(/\*\*/g, "^ "), node;  // same length: positions unchanged
    try {
      node = parse(source);
    } catch (err) {
      if (/^Unexpected end/.test(String(err && err.message)))
        throw cannotRead("the formula ends too early", offset + text.replace(/\s+$/, "").length + 1);
      var at = err && typeof err.char === "number" ? offset + err.char : null;
      throw cannotRead("this is not a formula here", at);
    }
    var tree;
    try { tree = toTree(node, variables, constantTokens(source), 0); } catch (err) {
      if (err instanceof ReadError) throw err;
      throw cannotRead("the formula is nested too deeply");
    }
    var decimals = decimalsOf(tree, []), stripped = text.trim();
    var literal = NUMBER.test(stripped) ? literalDigits(stripped) : null;
    function at(point, bump) {
      var x;
      try { x = value(tree, point || {}, bump || {}); } catch (err) { return NaN; }
      return typeof x === "number" && isFinite(x) ? x : NaN;
    }
    return {
      literal: literal,
      value: at,
      slack: function (point) {
        var x = at(point), total = 0;
        decimals.forEach(function (node) {
          var moved = at(point, { node: node, delta: node[2] });
          if (isFinite(moved) && isFinite(x)) total += Math.abs(moved - x);
        });
        return total;
      }
    };
  }

  function read(text, variables, offset) {
    offset = offset || 0;
    if (typeof text !== "string") throw cannotRead("expected text");
    if (!text.trim()) throw cannotRead("the answer is empty");
    precheck(text, offset);
    return formulaOf(engine.parse, text, variables, offset);
  }

  // ---------------------------------------------------------------------------------------------
  // Vectors, matrices, units
  // ---------------------------------------------------------------------------------------------
  function escapeRe(s) { return s.replace(/[.*+?^${}()|[\]\\\/]/g, "\\$&"); }

  function stripUnit(text, unit) {
    var candidates = UNITS.slice();
    if (unit && !has(candidates, unit)) candidates.push(unit);
    candidates.sort(function (a, b) { return b.length - a.length; });
    for (var i = 0; i < candidates.length; i++) {
      var candidate = candidates[i];
      var re = new RegExp("(?<=[\\d\\s)\\]])\\s*" + candidate.split(" ").map(escapeRe).join("\\s*\\*?\\s*") + "\\s*$");
      var m = re.exec(text);
      if (!m || !/[\d)\]]\s*$/.test(text.slice(0, m.index) || " ")) continue;
      if (candidate === unit) return text.slice(0, m.index);
      if (unit === "rad" && candidate === "deg")
        throw new ReadError("not correct", "not correct: the answer is in rad, not in degrees: give it in radians", "degrees");
      throw new ReadError("not correct", "not correct: this is in " + candidate + "; the answer is " +
        (unit ? "in " + unit : "without a unit"), "unit");
    }
    return text;
  }

  function splitTop(text, sep, start) {
    var parts = [], depth = 0, begin = 0;
    for (var i = 0; i < text.length; i++) {
      var ch = text[i];
      if (ch === "(" || ch === "[") depth += 1;
      else if (ch === ")" || ch === "]") depth -= 1;
      else if (ch === sep && depth === 0) { parts.push([text.slice(begin, i), start + begin]); begin = i + 1; }
    }
    parts.push([text.slice(begin), start + begin]);
    return parts;
  }

  var FUNCTION_END = new RegExp("(?:^|[^A-Za-z0-9_])(?:" + FUNCTIONS.join("|") + ")$");

  function isSpace(ch) { return /\s/.test(ch); }
  function isAlnum(ch) { return /[A-Za-z0-9]/.test(ch); }

  // Entries separated by spaces (Matlab's rule: "1 -2" is two entries, "1 - 2" one).
  function splitSpaces(text, start) {
    var out = [], begin = 0, depth = 0, i = 0;
    while (i < text.length) {
      var ch = text[i];
      if (ch === "(" || ch === "[") depth += 1;
      else if (ch === ")" || ch === "]") depth -= 1;
      else if (isSpace(ch) && depth === 0) {
        var j = i;
        while (j < text.length && isSpace(text[j])) j++;
        var before = text.slice(0, i).replace(/\s+$/, ""), after = text.slice(j);
        var ends = before.length > 0 && (isAlnum(before[before.length - 1]) || "._)]".indexOf(before[before.length - 1]) >= 0)
          && !FUNCTION_END.test(before);
        var starts = after.length > 0 && (isAlnum(after[0]) || ".([".indexOf(after[0]) >= 0 ||
          ((after[0] === "+" || after[0] === "-") && after.length > 1 && !isSpace(after[1])));
        if (ends && starts && before.slice(begin).trim()) { out.push([text.slice(begin, i), start + begin]); begin = j; }
        i = j;
        continue;
      }
      i++;
    }
    out.push([text.slice(begin), start + begin]);
    return out;
  }

  function unwrap(text, start) {
    var lead = text.length - text.replace(/^\s+/, "").length, body = text.trim();
    if (body.length < 2) return null;
    var pair = body[0] + body[body.length - 1];
    if (pair !== "[]" && pair !== "()") return null;
    var depth = 0;
    for (var i = 0; i < body.length; i++) {
      var ch = body[i];
      if (ch === "(" || ch === "[") depth += 1;
      else if (ch === ")" || ch === "]") { depth -= 1; if (depth === 0 && i < body.length - 1) return null; }
    }
    return [body.slice(1, -1), start + lead + 1];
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

  function rowBrackets(text) {
    var parts = splitTop(text, ",", 0);
    if (parts.length === 1) parts = splitTop(text, ";", 0);
    var rows = parts.map(function (p) { return unwrap(p[0], p[1]); });
    for (var i = 0; i < rows.length; i++) if (!rows[i] || parts[i][0].trim()[0] !== "[") return null;
    return rows;
  }

  function splitRows(text) {
    var inner = text, start = 0, unwrapped = unwrap(text, 0);
    if (unwrapped) {
      var body = unwrapped[0], top = topLevel(body);
      if (text.trim()[0] === "[" || top.indexOf(",") >= 0 || top.indexOf(";") >= 0 || splitSpaces(body, 0).length > 1) {
        inner = unwrapped[0];
        start = unwrapped[1];
      }
    }
    var rows = inner.trim()[0] === "[" ? rowBrackets(inner) : null;
    if (rows) rows = rows.map(function (r) { return [r[0], r[1] + start]; });
    else rows = splitTop(inner, ";", start);
    return rows.map(function (r) {
      if (topLevel(r[0]).indexOf(",") >= 0) return splitTop(r[0], ",", r[1]);
      if (r[0].trim()) return splitSpaces(r[0], r[1]);
      return [[r[0], r[1]]];
    });
  }

  // ---------------------------------------------------------------------------------------------
  // Verdicts (as helpers.practice.check)
  // ---------------------------------------------------------------------------------------------
  function within(x, v, rtol, atol, slack) { return isFinite(x) && Math.abs(x - v) <= atol + rtol * Math.abs(v) + (slack || 0); }

  function roundedTo(v, unit) { return Math.floor(v / unit + 0.5) * unit; }

  function digitsMatch(x, v, unit, units) {
    if (units === undefined) units = 1;
    return isFinite(x) && Math.abs(x - roundedTo(v, unit)) <= unit * (units + 1e-9);
  }

  function entryStatus(f, x, v, answer) {
    if (f.literal) {
      if (isFinite(x) && Math.abs(x - v) <= tolerance(v, answer.atol, f.literal.place)) return "ok";
      if (f.literal.digits < DIGITS && v !== 0 && digitsMatch(x, v, Number("1e" + f.literal.place), 0)) return "short";
      return "wrong";
    }
    return within(x, v, answer.rtol, answer.atol, f.slack()) ? "ok" : "wrong";
  }

  function matches(formulas, values, target, answer) {
    if (values.length !== target.length) return false;
    for (var i = 0; i < values.length; i++) if (entryStatus(formulas[i], values[i], target[i], answer) !== "ok") return false;
    return true;
  }

  function degrees(x) { return x * 180 / Math.PI; }

  // The (rows, columns) the answer's value is read in: its shape, or, for a vector with none typed as
  // a square matrix (k rows of k entries, k >= 2, k*k entries in all), [k, k]; null otherwise.
  function matrixShape(answer, rows) {
    if (answer.shape && answer.shape.length === 2) return [answer.shape[0], answer.shape[1]];
    var k = rows.length;
    if (k > 1 && rows.every(function (row) { return row.length === k; }) && k * k === answer.value.length) return [k, k];
    return null;
  }

  function vectorMistakes(answer, formulas, values, rows) {
    var expected = answer.value, i;
    var mistakes = answer.mistakes || [];
    for (i = 0; i < mistakes.length; i++) {
      var m = mistakes[i], target = Array.isArray(m.value) ? m.value : [m.value];
      if (matches(formulas, values, target, answer)) return feedback("not correct", "not correct: " + m.message, m.name);
    }
    var shape = matrixShape(answer, rows);
    if (shape) {
      var r = shape[0], c = shape[1], transposed = [];
      for (var j = 0; j < c; j++) for (i = 0; i < r; i++) transposed.push(expected[i * c + j]);
      var same = transposed.every(function (x, k) { return x === expected[k]; });
      if (!same && matches(formulas, values, transposed, answer))
        return feedback("not correct", "not correct: " + (rows.length > 1 ? "this is the transpose of the matrix"
          : "this is the matrix column by column: type it row by row"), "transposed");
    }
    var nonzero = expected.some(function (x) { return x !== 0; });
    if (nonzero && matches(formulas, values, expected.map(function (x) { return -x; }), answer))
      return feedback("not correct", "not correct: the sign is flipped", "sign");
    if (answer.unit === "rad" && nonzero && matches(formulas, values, expected.map(degrees), answer))
      return feedback("not correct", "not correct: this is in degrees; the answer is in rad", "degrees");
    return null;
  }

  function checkVector(answer, text) {
    text = stripUnit(text, answer.unit);
    var rows = splitRows(text), expected = answer.value, formulas = [], values = [], number = 0;
    rows.forEach(function (row) {
      row.forEach(function (e) {
        number += 1;
        if (!e[0].trim()) throw cannotRead("entry " + number + " is empty", e[1] + 1);
        var f = read(e[0], [], e[1]);
        formulas.push(f);
        values.push(f.value());
      });
    });
    if (values.length !== expected.length) {
      if (/\d,\d/.test(text))
        return feedback("cannot read", "cannot read this: use a decimal point (0.5, not 0,5): the answer has " +
          expected.length + " entries, you gave " + values.length, "decimal_comma");
      return feedback("not correct", "not correct: the answer has " + expected.length + " entries, you gave " + values.length);
    }
    if (answer.shape && answer.shape.length === 2 && rows.length > 1) {
      var r = answer.shape[0], c = answer.shape[1], tr = rows.length, tc = rows[0].length;
      if (rows.some(function (row) { return row.length !== tc; })) return feedback("cannot read", "cannot read this: the rows have different lengths");
      if (!(tr === r && tc === c) && !(tr === c && tc === r))
        return feedback("not correct", "not correct: the answer is a " + r + "\u00d7" + c + " matrix, you gave " + tr + "\u00d7" + tc);
    }
    var status = formulas.map(function (f, i) { return entryStatus(f, values[i], expected[i], answer); });
    if (status.every(function (s) { return s === "ok"; })) return feedback("correct", "correct");
    var mistake = vectorMistakes(answer, formulas, values, rows);
    if (mistake) return mistake;
    if (/\d,\d/.test(text)) return feedback("not correct", "not correct: use a decimal point (0.5, not 0,5)", "decimal_comma");
    var wrong = [], short = [];
    status.forEach(function (s, i) { if (s === "wrong") wrong.push(i + 1); else if (s === "short") short.push(i + 1); });
    var digits = "";
    if (short.length) digits = "give at least " + DIGITS + " significant digits (" +
      (short.length === 1 ? "entry " + short[0] : "entries " + short.join(", ")) + ")";
    if (!wrong.length) return feedback("not correct", "not correct: " + digits, "digits");
    if (wrong.length === 1 && expected.length > 1 && !short.length)
      return feedback("not correct", "not correct: entry " + wrong[0] + " is wrong; " +
        (expected.length > 2 ? "the others are right" : "the other is right"), "one_entry");
    var said = wrong.length === 1 ? "entry " + wrong[0] + " is wrong" : "entries " + wrong.join(", ") + " are wrong";
    return feedback("not correct", "not correct: " + said + (digits ? "; " + digits : ""));
  }

  function checkNumber(answer, text) {
    text = stripUnit(text, answer.unit);
    var f = read(text, []), x = f.value(), v = answer.value;
    var status = entryStatus(f, x, v, answer);
    if (status === "ok") return feedback("correct", "correct");
    var mistakes = answer.mistakes || [];
    for (var i = 0; i < mistakes.length; i++) {
      var m = mistakes[i];
      if (typeof m.value === "number" && entryStatus(f, x, m.value, answer) === "ok")
        return feedback("not correct", "not correct: " + m.message, m.name);
    }
    if (v !== 0 && entryStatus(f, x, -v, answer) === "ok") return feedback("not correct", "not correct: the sign is flipped", "sign");
    if (answer.unit === "rad" && v !== 0 && entryStatus(f, x, degrees(v), answer) === "ok")
      return feedback("not correct", "not correct: this is in degrees; the answer is in rad", "degrees");
    if (status === "short") return feedback("not correct", "not correct: give at least " + DIGITS + " significant digits", "digits");
    return feedback("not correct", "not correct: outside the tolerance of the answer");
  }

  function checkExpression(answer, text) {
    var f = read(text, answer.variables || []);
    var got = answer.points.map(function (p) { return f.value(p); });
    var slack = answer.points.map(function (p) { return f.slack(p); });
    function agrees(targets) {
      for (var i = 0; i < got.length; i++) if (!within(got[i], targets[i], answer.rtol, answer.atol, slack[i])) return false;
      return true;
    }
    var k = -1;
    for (var i = 0; i < got.length; i++) if (!within(got[i], answer.values[i], answer.rtol, answer.atol, slack[i])) { k = i; break; }
    if (k < 0) return feedback("correct", "correct");
    var mistakes = answer.mistakes || [];
    for (i = 0; i < mistakes.length; i++) {
      var m = mistakes[i];
      if (m.values && m.values.length && m.values.length === got.length && agrees(m.values))
        return feedback("not correct", "not correct: " + m.message, m.name);
    }
    if (answer.values.some(function (v) { return v !== 0; }) && agrees(answer.values.map(function (v) { return -v; })))
      return feedback("not correct", "not correct: the sign is flipped", "sign");
    var point = answer.points[k], x = got[k], v = answer.values[k];
    var where = Object.keys(point).map(function (n) { return n + " = " + fmt(point[n]); }).join(", ");
    var said;
    if (isFinite(x)) { var pair = fmtPair(x, v); said = "is " + pair[0] + " and the correct value is " + pair[1]; }
    else said = "has no finite value and the correct value is " + fmt(v);
    return feedback("not correct", "not correct: at " + where + " your answer " + said);
  }

  // The feedback on `text` typed as `answer` (an Answer's JSON): {verdict, message, mistake}. Never throws.
  function check(answer, text) {
    try {
      if (typeof text !== "string") throw cannotRead("expected text, got " + typeof text);
      if (text.length > MAX_LENGTH) throw cannotRead("the answer is longer than " + MAX_LENGTH + " characters");
      // a typographic minus and multiplication signs (a phone's keyboard, a copy from the page), one for one
      text = text.replace(/\u2212/g, "-").replace(/[\u00d7\u22c5\u00b7]/g, "*");
      if (answer.kind === "number") return checkNumber(answer, text);
      if (answer.kind === "vector") return checkVector(answer, text);
      return checkExpression(answer, text);
    } catch (err) {
      if (err instanceof ReadError) return feedback(err.verdict, err.message, err.mistake);
      // Anything else (a RangeError of a parser, say) is still only "cannot read", never a page error.
      return feedback("cannot read", "cannot read this: this is not a formula");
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

  // ---------------------------------------------------------------------------------------------
  // Progress, in this browser only: localStorage["r2-practice:<page>"] = {total, fields: {name: {text, verdict}}}
  // ---------------------------------------------------------------------------------------------
  var STORE_PREFIX = "r2-practice:";

  function storage() {
    try { return window.localStorage || null; } catch (err) { return null; }  // blocked: no progress kept
  }

  function loadProgress(page) {
    var store = storage();
    if (!store || !page) return null;
    try {
      var saved = JSON.parse(store.getItem(STORE_PREFIX + page) || "null");
      return saved && typeof saved === "object" && saved.fields && typeof saved.fields === "object" ? saved : null;
    } catch (err) { return null; }
  }

  function saveProgress(field, text, verdict) {
    var store = storage(), page = field.getAttribute("data-page"), name = field.getAttribute("data-name");
    if (!store || !page || !name) return;
    var saved = loadProgress(page) || { fields: {} };
    saved.total = parseInt(field.getAttribute("data-page-answers"), 10) || 0;
    saved.fields[name] = { text: String(text).slice(0, MAX_LENGTH), verdict: verdict };
    try { store.setItem(STORE_PREFIX + page, JSON.stringify(saved)); } catch (err) { /* full or blocked */ }
  }

  function solved(saved) {
    if (!saved || !saved.total) return false;
    var correct = 0;
    Object.keys(saved.fields).forEach(function (k) { if (saved.fields[k] && saved.fields[k].verdict === "correct") correct += 1; });
    return correct >= saved.total;
  }

  // The Practice index: how many exercises of each kind are solved here, and a button that forgets them.
  function showProgress(block) {
    var kinds;
    try { kinds = JSON.parse(block.getAttribute("data-kinds")); } catch (err) { return; }
    block.querySelectorAll(".r2-progress-kind").forEach(function (item) {
      var pages = kinds[item.getAttribute("data-kind")] || [], count = 0;
      pages.forEach(function (page) { if (solved(loadProgress(page))) count += 1; });
      var out = item.querySelector(".r2-progress-count");
      if (out) out.textContent = String(count);
      item.setAttribute("data-solved", String(count));
    });
    block.setAttribute("data-r2-progress", "ready");
  }

  function bindProgress(block) {
    var button = block.querySelector(".r2-progress-clear");
    if (button) button.addEventListener("click", function () {
      var store = storage();
      if (store) {
        var keys = [];
        for (var i = 0; i < store.length; i++) if (String(store.key(i)).indexOf(STORE_PREFIX) === 0) keys.push(store.key(i));
        keys.forEach(function (k) { store.removeItem(k); });
      }
      showProgress(block);
      var note = block.querySelector(".r2-progress-note");
      if (note) note.textContent = "Your progress on this computer is cleared.";
    });
    showProgress(block);
  }

  function checkField(field, restoring) {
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
    field.setAttribute("data-mistake", result.mistake || "");
    if (!restoring) saveProgress(field, input.value, result.verdict);
  }

  function bind(field) {
    var input = field.querySelector(".r2-answer-input"), button = field.querySelector(".r2-answer-check");
    input.addEventListener("keydown", function (ev) {
      if (ev.key === "Enter") { ev.preventDefault(); checkField(field); }
    });
    button.addEventListener("click", function () { checkField(field); });
  }

  function restore(fields) {
    var byPage = {};
    fields.forEach(function (field) {
      var page = field.getAttribute("data-page");
      if (!(page in byPage)) byPage[page] = loadProgress(page);
      var saved = byPage[page], name = field.getAttribute("data-name");
      var entry = saved && saved.fields[name];
      if (entry && typeof entry.text === "string" && entry.text) {
        field.querySelector(".r2-answer-input").value = entry.text;
        field.setAttribute("data-restored", "1");
      }
    });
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
    document.querySelectorAll(".r2-progress[data-kinds]").forEach(bindProgress);
    var fields = [].slice.call(document.querySelectorAll(".r2-answer[data-answer]"));
    if (!fields.length) return;
    fields.forEach(bind);
    restore(fields);
    loadMath(function (mathjs) {
      if (!mathjs) {
        fields.forEach(function (f) { show(f, { verdict: "", message: "the checker could not load (vendor/mathjs/math.js is missing)" }); });
        return;
      }
      engine = makeEngine(mathjs);
      document.documentElement.setAttribute("data-r2-practice", "ready");
      fields.forEach(function (f) {
        if (f.getAttribute("data-pending")) { f.removeAttribute("data-pending"); checkField(f); }
        else if (f.getAttribute("data-restored")) checkField(f, true);
      });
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
