// The static book: a slider with no kernel behind it says so next to it, and points to the animation.
// Panels built with helpers.panel carry a hidden note (.r2-kernel-note) that r2-offline.css reveals;
// a slider outside such a panel gets a note added here. Each note links to the page's first animation.
(function () {
  "use strict";
  var GENERIC = "<b>This slider needs a live Python kernel.</b> In the static book it moves but the " +
    "output does not change. Run the notebook live with <code>make lab</code>.";

  function firstAnimation() {
    var anim = document.querySelector(".cell_output .animation");
    if (!anim) return null;
    var output = anim.closest(".cell_output") || anim;
    if (!output.id) output.id = "r2-animation";
    return output;
  }

  // On a page with no animation, the note's pointer to one (helpers.panel.KERNEL_NOTE) is dropped.
  function withoutAnimation(note) {
    var walker = document.createTreeWalker(note, NodeFilter.SHOW_TEXT);
    for (var n = walker.nextNode(); n; n = walker.nextNode()) {
      if (/Watch the animation on this page, or run/.test(n.textContent)) {
        n.textContent = n.textContent.replace(/Watch the animation on this page, or run/, "Run");
      }
    }
  }

  function decorate() {
    document.querySelectorAll(".widget-slider").forEach(function (slider) {
      if (slider.closest(".r2-panel")) return;
      var output = slider.closest(".cell_output") || slider.parentElement;
      if (!output || output.querySelector(".r2-kernel-note-generic")) return;
      var note = document.createElement("div");
      note.className = "r2-kernel-note r2-kernel-note-generic";
      note.innerHTML = GENERIC;
      var widgets = slider.closest(".jupyter-widgets") || slider;
      widgets.parentNode.insertBefore(note, widgets);
    });
    var anim = firstAnimation();
    document.querySelectorAll(".r2-kernel-note").forEach(function (note) {
      if (!anim) { withoutAnimation(note); return; }
      if (note.querySelector("a.r2-to-animation")) return;
      var link = document.createElement("a");
      link.className = "r2-to-animation";
      link.href = "#" + anim.id;
      link.textContent = "Go to the animation \u2192";
      note.appendChild(document.createTextNode(" "));
      note.appendChild(link);
    });
  }

  function start() {
    decorate();
    // The widget manager renders the stored widgets after the page has loaded.
    var pending = false;
    new MutationObserver(function () {
      if (pending) return;
      pending = true;
      window.requestAnimationFrame(function () { pending = false; decorate(); });
    }).observe(document.body, { childList: true, subtree: true });
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();

// Long formulas stay inside the column. MathJax 3 cannot break an inline formula, so one that is
// wider than its line (a phone, a narrow column) becomes a box of its own that scrolls sideways
// (.r2-wide-math in r2-offline.css), instead of running past the column. Checked again on resize;
// document.documentElement.dataset.r2MathFitted is set once the typeset page has been checked.
(function () {
  "use strict";
  function lineWidth(el) {
    var block = el.parentElement;
    while (block && getComputedStyle(block).display.indexOf("inline") === 0) block = block.parentElement;
    if (!block) return Infinity;
    var s = getComputedStyle(block);
    return block.clientWidth - parseFloat(s.paddingLeft) - parseFloat(s.paddingRight);
  }

  function fit() {
    document.querySelectorAll('mjx-container:not([display="true"])').forEach(function (m) {
      m.classList.remove("r2-wide-math");
      var width = m.getBoundingClientRect().width;
      if (width > lineWidth(m) + 0.5) m.classList.add("r2-wide-math");
    });
    document.documentElement.dataset.r2MathFitted = "true";
  }

  function whenTypeset() {
    var tries = 0;
    (function wait() {
      var mj = window.MathJax;
      if (mj && mj.startup && mj.startup.promise) { mj.startup.promise.then(fit); return; }
      if (!document.querySelector('script[src*="mathjax"]') || ++tries > 600) { fit(); return; }
      setTimeout(wait, 50);
    })();
  }

  var timer = null;
  window.addEventListener("resize", function () {
    clearTimeout(timer);
    timer = setTimeout(fit, 100);
  });
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", whenTypeset);
  else whenTypeset();
})();
