// Counts the figures of a page once it has loaded, and the formulas once MathJax has typeset
// them, and writes both on <body> (data-figures="loaded/total", data-maths="n rendered, k
// errors"), so that a headless browser (tests/regression/test_docs_site.py) can tell a page
// whose figures and formulas all arrived from one with a broken image or a TeX error.
window.addEventListener("load", function () {
  var imgs = Array.prototype.slice.call(document.images);
  var ok = imgs.filter(function (im) { return im.complete && im.naturalWidth > 0; }).length;
  document.body.setAttribute("data-figures", ok + "/" + imgs.length);
  function countMaths() {
    var maths = document.querySelectorAll("mjx-container").length;
    var errors = document.querySelectorAll("mjx-merror").length;
    document.body.setAttribute("data-maths", maths + " rendered, " + errors + " errors");
  }
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    MathJax.startup.promise.then(countMaths);
  } else {
    countMaths();
  }
});
