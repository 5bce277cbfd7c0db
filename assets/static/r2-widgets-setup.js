// Loaded between require.js and the widget manager (nb_ipywidgets_js in _config.yml), on pages with
// stored widgets only: the widget manager's paths, its MathJax 2 call, and names for the sliders.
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

  // 3. Accessible names for the sliders. An ipywidgets slider is a noUiSlider whose handle (role=slider,
  //    the element that takes the keyboard) has no name: screen readers say only "slider" (axe
  //    aria-input-field-name). The widget's description is its visible label: the handle is labelled by
  //    it (aria-labelledby, so that a typeset label is read as math). The widget manager renders after
  //    the page has loaded and may re-render a slider, so this runs again on every change of the page.
  //    A panel's picture (helpers.ui.panel) carries its text alternative as its title; it becomes its alt.
  var labelled = 0;
  function labelSliders() {
    document.querySelectorAll("img.widget-image[title]").forEach(function (img) {
      if (img.alt !== img.title) img.alt = img.title;
    });
    document.querySelectorAll(".widget-slider, .widget-hslider, .widget-vslider").forEach(function (slider) {
      var label = slider.querySelector(":scope > .widget-label");
      if (!label || !label.textContent.trim()) return;
      if (!label.id) label.id = "r2-slider-label-" + (++labelled);
      slider.querySelectorAll(".noUi-handle").forEach(function (handle) {
        if (handle.getAttribute("aria-labelledby") !== label.id) handle.setAttribute("aria-labelledby", label.id);
      });
    });
  }
  function watchSliders() {
    labelSliders();
    var pending = false;
    new MutationObserver(function () {
      if (pending) return;
      pending = true;
      window.requestAnimationFrame(function () { pending = false; labelSliders(); });
    }).observe(document.body, { childList: true, subtree: true });
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", watchSliders);
  else watchSliders();
})();
