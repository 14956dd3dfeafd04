// Counts the figures of a page once it has loaded, and the formulas once MathJax has typeset
// them, and writes both on <body>: data-figures="loaded/total" and data-maths="n of m rendered,
// k errors" (m the page's formulas, n those MathJax typeset; k those it drew as an error: a
// TeX error box or, for an undefined macro, its name in red). A headless browser
// (tests/regression/test_docs_site.py) then tells a page whose figures and formulas all
// arrived from one with a broken image or a TeX mistake.
window.addEventListener("load", function () {
  var imgs = Array.prototype.slice.call(document.images);
  var ok = imgs.filter(function (im) { return im.complete && im.naturalWidth > 0; }).length;
  document.body.setAttribute("data-figures", ok + "/" + imgs.length);
  function countMaths() {
    var total = document.querySelectorAll(".math").length;
    var maths = document.querySelectorAll("mjx-container").length;
    var errors = document.querySelectorAll("mjx-merror, [mathcolor='red'], mjx-container [style*='color: red']").length;
    document.body.setAttribute("data-maths", maths + " of " + total + " rendered, " + errors + " errors");
  }
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    MathJax.startup.promise.then(countMaths);
  } else {
    countMaths();
  }
});
