// Wide display equations and tables scroll sideways inside their own box on a narrow screen
// (book.css). A phone shows no scroll bar until the reader touches the box, so each one that
// is wider than the column gets the class bk-scrolls (a shadow at the edge where more is
// hidden) and, just after it, a line saying that it scrolls. Checked again when MathJax has
// typeset the page and when the window changes size.
(function () {
  "use strict";
  const SELECTOR = "div.math > mjx-container[display='true'], article table, div.cell_output table";
  const HINT = "bk-scroll-hint";

  function mark() {
    for (const box of document.querySelectorAll(SELECTOR)) {
      const wide = box.scrollWidth > box.clientWidth + 1;
      box.classList.toggle("bk-scrolls", wide);
      const anchor = box.closest("div.math") || box;
      let hint = anchor.nextElementSibling;
      if (!(hint && hint.classList.contains(HINT))) hint = null;
      if (wide && !hint) {
        hint = document.createElement("p");
        hint.className = HINT;
        hint.textContent = "⟷ wider than the screen: swipe sideways to see all of it";
        anchor.after(hint);
      } else if (!wide && hint) {
        hint.remove();
      }
    }
  }

  let pending = 0;
  function soon() {
    cancelAnimationFrame(pending);
    pending = requestAnimationFrame(mark);
  }
  function start() {
    mark();
    window.addEventListener("resize", soon);
    const mj = window.MathJax;
    if (mj && mj.startup && mj.startup.promise) mj.startup.promise.then(soon);
    // MathJax may load after this script: look again once it has typeset the page, and say so
    // (data-bk-scroll-hints="ready" on <html>, which the layout test waits for)
    window.addEventListener("load", () => {
      const typeset = window.MathJax && MathJax.startup && MathJax.startup.promise;
      Promise.resolve(typeset).then(() =>
        requestAnimationFrame(() => {
          mark();
          document.documentElement.dataset.bkScrollHints = "ready";
        }),
      );
    });
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
