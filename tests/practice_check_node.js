// The page's checker (assets/static/r2-practice.js) under Node, with the vendored math.js and no DOM,
// for tests/test_practice_check.py: reads [{answer, text}, ...] as JSON on stdin, prints the feedback
// of each as JSON. The page's engine is set by a hook added to the source text here, not in the page.
const fs = require("fs");
const [script, mathjs] = process.argv.slice(2);
const source = fs.readFileSync(script, "utf8")
  .replace("var engine = null;", "var engine = null; window.__setEngine = function (m) { engine = makeEngine(m); };");
global.window = { location: { href: "file:///practice/page.html" } };
global.document = { currentScript: null, readyState: "complete", querySelectorAll: () => [],
  documentElement: { setAttribute() {} } };
eval(source);  // the checker's own file, not a student's text
window.__setEngine(require(mathjs));
const cases = JSON.parse(fs.readFileSync(0, "utf8"));
process.stdout.write(JSON.stringify(cases.map((c) => window.r2Practice.check(c.answer, c.text))));
