// A small, deterministic SVG line-plot writer for the HTML report.
//
//   SvgPlot plot(560, 340);
//   plot.set_id("B-grf");                       // unique within a page
//   plot.set_title("Ground reaction forces");
//   plot.x_axis().label = "t (s)";
//   plot.y_axis().label = "force (N)";
//   plot.AddInterval({0.0, 0.36, "#eeeeee", "single support"});
//   plot.AddMarker({0.36, "t_{c}", "#333333"});
//   plot.AddSeries({"\u03bb_{y}", "#d9480f", t, lambda_y});
//   std::string svg = plot.Render();          // a complete <svg> element
//
// Every text (title, labels, legend, markers) may carry sub- and
// superscripts: "t_{c}", "sl^{IG}" (RichText below). Marker labels sit in
// rows above the plot box, never on the data and never on each other; each
// row they need makes the figure taller (Height()). The legend lists only
// what is drawn: a series with no finite point or an empty band has none.
//
// The output depends on the inputs only (fixed number formatting, no
// clocks, no random ids), so a report regenerated from the same files is
// byte-identical. Non-finite points (and non-positive ones on a log axis)
// break a line rather than being drawn. Pitfall: ids of clip paths derive
// from set_id(); two plots with the same id on one page share a clip path.
#ifndef WALKOPT_SVG_PLOT_H_
#define WALKOPT_SVG_PLOT_H_

#include <string>
#include <vector>

namespace walkopt {

// &, <, >, " and ' as entities: safe in XML text and attribute values.
std::string XmlEscape(const std::string& text);
// A number for SVG coordinates: fixed two decimals, "-0.00" written "0.00".
std::string SvgNumber(double value);

// Rich text: "_{...}" is a subscript and "^{...}" a superscript, so that
// symbols read as in the formulation (t_{c}, \u03c4_{2F}, P_{4}); a "_" or
// "^" not followed by "{" is an ordinary character ("right_shank").
struct TextRun {
  std::string text;
  int shift = 0;  // -1 subscript, 0 on the baseline, +1 superscript
};
std::vector<TextRun> ParseRichText(const std::string& text);
// The text without markup ("t_c", "sl^IG"), for SVG <title> elements.
std::string PlainText(const std::string& text);
// Escaped SVG text content, the shifted runs as <tspan>s with dy and a
// smaller font (baseline-shift is not supported everywhere).
std::string SvgRichText(const std::string& text, double font_size);
// The number of characters shown: UTF-8 code points, markup not counted.
size_t VisibleLength(const std::string& text);

struct PlotAxis {
  std::string label;  // with its unit, e.g. "t (s)"
  bool log = false;   // decades; only positive values are drawn
  // Fixed limits; NaN: from the data (padded to round ticks).
  double min;
  double max;
  PlotAxis();
};

struct PlotSeries {
  std::string label;   // legend text; empty: not in the legend
  std::string colour;  // any SVG colour
  std::vector<double> x, y;
  double width = 2.0;     // stroke width, px
  std::string dash = "";  // stroke-dasharray, e.g. "6 3"; empty: solid
  bool markers = false;   // a dot at every finite point
  bool line = true;       // false: markers only
  double opacity = 1.0;
};

// A shaded band over x in [x0, x1], across the whole plot height.
struct PlotInterval {
  double x0 = 0.0, x1 = 0.0;
  std::string colour;
  std::string label;  // legend text; empty: not in the legend
  double opacity = 1.0;
};

// A vertical line at x with a label above the plot box.
struct PlotMarker {
  double x = 0.0;
  std::string label;
  std::string colour = "#333333";
  std::string dash = "4 3";
};

// Text at data coordinates.
struct PlotText {
  double x = 0.0, y = 0.0;
  std::string text;
  std::string anchor = "start";  // SVG text-anchor
  std::string colour = "#333333";
};

// A polyline whose points move through `frames` (SMIL <animate>, looping):
// every frame must have the same number of points.
struct PlotAnimation {
  std::vector<std::vector<double>> frames_x, frames_y;
  std::string colour;
  double width = 4.0;
  double seconds = 3.0;  // one loop
  std::string label;     // legend text; empty: not in the legend
};

// The computed extent and ticks of one axis (after Render or Layout).
struct AxisLayout {
  double min = 0.0, max = 1.0;
  std::vector<double> ticks;
};

class SvgPlot {
 public:
  SvgPlot(int width, int height);

  void set_id(const std::string& id) { id_ = id; }
  void set_title(const std::string& title) { title_ = title; }
  // One unit of x as long as one unit of y on screen (stick figures).
  void set_equal_aspect(bool equal) { equal_aspect_ = equal; }
  // Extra class names of the <svg> element.
  void set_css_class(const std::string& css_class) { css_class_ = css_class; }
  PlotAxis& x_axis() { return x_axis_; }
  PlotAxis& y_axis() { return y_axis_; }

  void AddSeries(PlotSeries series) { series_.push_back(std::move(series)); }
  void AddInterval(PlotInterval interval) {
    intervals_.push_back(std::move(interval));
  }
  void AddMarker(PlotMarker marker) { markers_.push_back(std::move(marker)); }
  void AddText(PlotText text) { texts_.push_back(std::move(text)); }
  void AddAnimation(PlotAnimation animation) {
    animations_.push_back(std::move(animation));
  }

  // Axis extents and ticks from the data, as Render draws them.
  AxisLayout LayoutX() const;
  AxisLayout LayoutY() const;

  // The figure's height: the one given plus the rows of marker labels.
  int Height() const;

  // A complete <svg> element with xmlns, viewBox and a <title>: valid both
  // inline in HTML and as a file of its own.
  std::string Render() const;

 private:
  struct Box {
    double left, top, width, height;
  };
  struct MarkerLabel;
  struct Frame;
  struct LegendEntry;

  void DataExtent(bool x, double* lo, double* hi) const;
  Box PlotBox(int legend_rows, int marker_rows) const;
  void LayoutAxes(int marker_rows, Frame* f) const;
  Frame Layout() const;
  std::vector<MarkerLabel> PlaceMarkerLabels(const Frame& f) const;
  bool Drawn(const PlotSeries& series) const;
  std::vector<LegendEntry> Legend() const;
  int LegendRows(const std::vector<LegendEntry>& legend) const;

  void RenderIntervals(const Frame& f, std::string* out) const;
  void RenderGrid(const Frame& f, std::string* out) const;
  void RenderSeries(const Frame& f, std::string* out) const;
  void RenderAnimations(const Frame& f, std::string* out) const;
  void RenderMarkers(const Frame& f, std::string* out) const;
  void RenderTexts(const Frame& f, std::string* out) const;
  void RenderAxes(const Frame& f, std::string* out) const;
  void RenderLegend(const std::vector<LegendEntry>& legend, const Box& box,
                    std::string* out) const;

  int width_, height_;
  std::string id_ = "plot";
  std::string title_;
  std::string css_class_;
  bool equal_aspect_ = false;
  PlotAxis x_axis_, y_axis_;
  std::vector<PlotSeries> series_;
  std::vector<PlotInterval> intervals_;
  std::vector<PlotMarker> markers_;
  std::vector<PlotText> texts_;
  std::vector<PlotAnimation> animations_;
};

// Round ticks (1, 2, 5 x 10^k) covering [lo, hi], about `target` of them.
std::vector<double> LinearTicks(double lo, double hi, int target);
// Tick text: the fewest digits that tell neighbouring ticks apart.
std::string TickLabel(double value, double step);

}  // namespace walkopt

#endif  // WALKOPT_SVG_PLOT_H_
