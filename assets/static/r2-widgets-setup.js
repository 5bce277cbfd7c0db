// Loaded between require.js and the widget manager (nb_ipywidgets_js in _config.yml), on pages with
// stored widgets only.
(function () {
  "use strict";
  // 1. The widget manager (an AMD module) finds its fonts next to the URL that require.js resolves
  //    for "@jupyter-widgets/html-manager/dist": point that at the book's own copy, not a CDN.
  var here = (document.currentScript && document.currentScript.src) || document.baseURI;
  var base = new URL("../vendor/html-manager", here).href;
  window.require.config({ paths: { "@jupyter-widgets/html-manager/dist": base } });

  // 2. The widget manager typesets widget labels with the MathJax 2 call MathJax.Hub.Queue; the
  //    book loads MathJax 3, which has no Hub. Translate that call to MathJax 3's typesetPromise.
  //    MathJax 3 replaces window.MathJax when it starts, so the shim is set again once it is ready.
  var pending = [];
  var hub = {
    Queue: function (job) {
      var element = job && job[2];
      if (!element) return;
      var mj = window.MathJax;
      if (mj && mj.startup && mj.startup.promise && mj.typesetPromise) {
        mj.startup.promise.then(function () { return mj.typesetPromise([element]); });
      } else {
        pending.push(element);
      }
    },
  };
  var config = (window.MathJax = window.MathJax || {});
  config.Hub = hub;
  config.startup = config.startup || {};
  var ready = config.startup.ready;
  config.startup.ready = function () {
    if (ready) ready(); else window.MathJax.startup.defaultReady();
    window.MathJax.Hub = hub;
    window.MathJax.startup.promise.then(function () {
      var elements = pending.splice(0);
      return elements.length ? window.MathJax.typesetPromise(elements) : null;
    });
  };
})();
