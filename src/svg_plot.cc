#include "svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace walkopt {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFontSize = 12.0;
// Average advance of a character of a 12 px sans-serif font: legends are
// laid out without a font engine, so this is an estimate on the wide side.
constexpr double kCharWidth = 6.8;
constexpr double kLegendRowHeight = 18.0;
constexpr double kLegendSwatch = 22.0;
constexpr double kMarkerFontSize = 11.0;
constexpr double kMarkerCharWidth = kCharWidth * kMarkerFontSize / kFontSize;
// Room for one line of 11 px text with a subscript below its baseline.
constexpr double kMarkerRowHeight = 15.0;
// Between a label's baseline and the next row (or the plot box) below it.
constexpr double kMarkerBaselineGap = 6.0;
constexpr double kMarkerLabelGap = 8.0;  // between labels in a row

std::string Printf(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

bool Usable(double value, bool log) {
  return std::isfinite(value) && (!log || value > 0.0);
}

double AxisValue(double value, bool log) {
  return log ? std::log10(value) : value;
}

std::string Attribute(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + XmlEscape(value) + "\"";
}

std::string StrokeAttributes(const std::string& colour, double width,
                             const std::string& dash, double opacity) {
  std::string out = Attribute("stroke", colour) + " stroke-width=\"" +
                    SvgNumber(width) + "\"";
  if (!dash.empty()) out += Attribute("stroke-dasharray", dash);
  if (opacity < 1.0) out += " stroke-opacity=\"" + SvgNumber(opacity) + "\"";
  return out;
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string SvgNumber(double value) {
  std::string text = Printf("%.2f", value);
  return text == "-0.00" ? "0.00" : text;
}

std::vector<TextRun> ParseRichText(const std::string& text) {
  std::vector<TextRun> runs(1);
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool opens = (c == '_' || c == '^') && i + 1 < text.size() &&
                       text[i + 1] == '{' && runs.back().shift == 0;
    if (opens) {
      runs.push_back({"", c == '_' ? -1 : 1});
      ++i;
    } else if (c == '}' && runs.back().shift != 0) {
      runs.push_back({"", 0});
    } else {
      runs.back().text += c;
    }
  }
  std::vector<TextRun> nonempty;
  for (TextRun& run : runs) {
    if (!run.text.empty()) nonempty.push_back(std::move(run));
  }
  return nonempty;
}

std::string PlainText(const std::string& text) {
  std::string out;
  for (const TextRun& run : ParseRichText(text)) {
    out += (run.shift < 0 ? "_" : run.shift > 0 ? "^" : "") + run.text;
  }
  return out;
}

std::string SvgRichText(const std::string& text, double font_size) {
  std::string out;
  double offset = 0.0;  // the current run's dy from the baseline
  for (const TextRun& run : ParseRichText(text)) {
    const double target = run.shift < 0   ? 0.25 * font_size
                          : run.shift > 0 ? -0.4 * font_size
                                          : 0.0;
    if (target == offset) {
      out += XmlEscape(run.text);
      continue;
    }
    out += "<tspan dy=\"" + SvgNumber(target - offset) + "\"";
    if (run.shift != 0) {
      out += " font-size=\"" + SvgNumber(0.75 * font_size) + "\"";
    }
    out += ">" + XmlEscape(run.text) + "</tspan>";
    offset = target;
  }
  return out;
}

size_t VisibleLength(const std::string& text) {
  size_t n = 0;
  for (const TextRun& run : ParseRichText(text)) {
    for (unsigned char c : run.text) n += (c & 0xC0) != 0x80;
  }
  return n;
}

PlotAxis::PlotAxis() : min(kNaN), max(kNaN) {}

std::vector<double> LinearTicks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    step = factor * magnitude;
    if (step >= raw) break;
  }
  const double first = std::floor(lo / step + 1e-9);
  const double last = std::ceil(hi / step - 1e-9);
  // A step that underflowed (a span near the smallest doubles) gives no
  // usable ticks, only the ends.
  if (!(step > 0.0) || !std::isfinite(first) || !std::isfinite(last) ||
      last - first > 1000.0) {
    return {lo, hi};
  }
  std::vector<double> ticks;
  for (double k = first; k <= last + 0.5; k += 1.0) {
    const double tick = k * step;
    ticks.push_back(std::fabs(tick) < 1e-12 * step ? 0.0 : tick);
  }
  return ticks;
}

std::string TickLabel(double value, double step) {
  if (std::fabs(value) < 1e-9 * std::fabs(step)) return "0";
  const double magnitude = std::fabs(value);
  if (magnitude >= 1e5 || magnitude < 1e-4) return Printf("%.3g", value);
  const int decimals =
      step > 0.0
          ? std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)))
          : 3;
  char format[16];
  std::snprintf(format, sizeof(format), "%%.%df", std::min(decimals, 6));
  return Printf(format, value);
}

// ---------------------------------------------------------------------------
// Layout.

// A marker's label: which marker, which side of its line, which row above
// the plot box (0: the lowest).
struct SvgPlot::MarkerLabel {
  size_t marker = 0;
  bool start = true;  // text-anchor start, right of the line
  int row = 0;
  double lo = 0.0, hi = 0.0;  // the text's extent, px
  // The line goes on up to its label (no label below is in the way), so
  // that a label in a higher row still points at its line.
  bool leader = false;
};

struct SvgPlot::Frame {
  AxisLayout x, y;
  Box box;
  bool x_log = false, y_log = false;
  int marker_rows = 0;
  std::vector<MarkerLabel> labels;

  double Px(double v) const {
    const double lo = AxisValue(x.min, x_log), hi = AxisValue(x.max, x_log);
    return box.left + (AxisValue(v, x_log) - lo) / (hi - lo) * box.width;
  }
  double Py(double v) const {
    const double lo = AxisValue(y.min, y_log), hi = AxisValue(y.max, y_log);
    return box.top + box.height -
           (AxisValue(v, y_log) - lo) / (hi - lo) * box.height;
  }
  std::string Point(double vx, double vy) const {
    return SvgNumber(Px(vx)) + "," + SvgNumber(Py(vy));
  }
};

struct SvgPlot::LegendEntry {
  std::string label;
  std::string colour;
  std::string dash;
  bool band = false;
  bool marker = false;
  double width = 2.0;
  double opacity = 1.0;
};

SvgPlot::SvgPlot(int width, int height) : width_(width), height_(height) {}

void SvgPlot::DataExtent(bool x, double* lo, double* hi) const {
  const bool log = x ? x_axis_.log : y_axis_.log;
  *lo = std::numeric_limits<double>::infinity();
  *hi = -std::numeric_limits<double>::infinity();
  auto take = [&](double v) {
    if (Usable(v, log)) {
      *lo = std::min(*lo, v);
      *hi = std::max(*hi, v);
    }
  };
  for (const PlotSeries& s : series_) {
    for (double v : x ? s.x : s.y) take(v);
  }
  for (const PlotAnimation& a : animations_) {
    for (const auto& frame : x ? a.frames_x : a.frames_y) {
      for (double v : frame) take(v);
    }
  }
  for (const PlotText& t : texts_) take(x ? t.x : t.y);
  if (x) {
    for (const PlotInterval& i : intervals_) {
      take(i.x0);
      take(i.x1);
    }
    for (const PlotMarker& m : markers_) take(m.x);
  }
  const PlotAxis& axis = x ? x_axis_ : y_axis_;
  if (Usable(axis.min, log)) *lo = axis.min;
  if (Usable(axis.max, log)) *hi = axis.max;
  if (!(*lo <= *hi)) {  // no data
    *lo = log ? 1.0 : 0.0;
    *hi = log ? 10.0 : 1.0;
  }
  // A linear span at the rounding of its values, or so small that its
  // tick step would underflow, draws as a constant.
  const double span = *hi - *lo;
  const bool flat =
      log ? *lo == *hi
          : span <= 1e-12 * std::max(std::fabs(*lo), std::fabs(*hi)) ||
                span < 1e-280;
  if (flat) {
    if (log) {
      *lo /= 10.0;
      *hi *= 10.0;
    } else {
      const double mid = 0.5 * (*lo + *hi);
      const double pad = std::fabs(mid) < 1e-280 ? 1.0 : 0.1 * std::fabs(mid);
      *lo = mid - pad;
      *hi = mid + pad;
    }
  }
}

bool SvgPlot::Drawn(const PlotSeries& series) const {
  const size_t n = std::min(series.x.size(), series.y.size());
  for (size_t i = 0; i < n; ++i) {
    if (Usable(series.x[i], x_axis_.log) && Usable(series.y[i], y_axis_.log))
      return true;
  }
  return false;
}

std::vector<SvgPlot::LegendEntry> SvgPlot::Legend() const {
  std::vector<LegendEntry> legend;
  for (const PlotSeries& s : series_) {
    if (s.label.empty() || !Drawn(s)) continue;
    LegendEntry e;
    e.label = s.label;
    e.colour = s.colour;
    e.dash = s.dash;
    e.marker = s.markers && !s.line;
    e.width = s.width;
    e.opacity = s.opacity;
    legend.push_back(e);
  }
  for (const PlotAnimation& a : animations_) {
    if (a.label.empty()) continue;
    LegendEntry e;
    e.label = a.label;
    e.colour = a.colour;
    e.width = std::min(a.width, 4.0);
    legend.push_back(e);
  }
  for (const PlotInterval& i : intervals_) {
    // An empty band (t_c = T: no double support) is not drawn.
    if (i.label.empty() || !(std::fabs(i.x1 - i.x0) > 0.0)) continue;
    LegendEntry e;
    e.label = i.label;
    e.colour = i.colour;
    e.band = true;
    e.opacity = i.opacity;
    legend.push_back(e);
  }
  return legend;
}

namespace {

double EntryWidth(const std::string& label) {
  return kLegendSwatch + 6.0 + kCharWidth * VisibleLength(label) + 16.0;
}

}  // namespace

int SvgPlot::LegendRows(const std::vector<LegendEntry>& legend) const {
  if (legend.empty()) return 0;
  const double available = width_ - 24.0;
  int rows = 1;
  double used = 0.0;
  for (const LegendEntry& e : legend) {
    const double w = EntryWidth(e.label);
    if (used > 0.0 && used + w > available) {
      ++rows;
      used = 0.0;
    }
    used += w;
  }
  return rows;
}

// The rows of marker labels go between the title and the box and make the
// figure taller: the box keeps its size.
SvgPlot::Box SvgPlot::PlotBox(int legend_rows, int marker_rows) const {
  const double top = title_.empty() ? 14.0 : 34.0;
  const double left = y_axis_.label.empty() ? 52.0 : 70.0;
  const double bottom =
      (x_axis_.label.empty() ? 26.0 : 44.0) + kLegendRowHeight * legend_rows;
  Box box;
  box.left = left;
  box.top = top + kMarkerRowHeight * marker_rows;
  box.width = std::max(10.0, width_ - left - 18.0);
  box.height = std::max(10.0, height_ - top - bottom);
  return box;
}

namespace {

AxisLayout LogLayout(double lo, double hi) {
  AxisLayout layout;
  const double first = std::floor(std::log10(lo) + 1e-9);
  double last = std::ceil(std::log10(hi) - 1e-9);
  if (last <= first) last = first + 1.0;
  layout.min = std::pow(10.0, first);
  layout.max = std::pow(10.0, last);
  const int decades = static_cast<int>(last - first);
  const int every = std::max(1, (decades + 7) / 8);
  for (int k = 0; k <= decades; k += every) {
    layout.ticks.push_back(std::pow(10.0, first + k));
  }
  return layout;
}

AxisLayout FreeLayout(double lo, double hi, int target) {
  AxisLayout layout;
  layout.min = lo;
  layout.max = hi;
  for (double t : LinearTicks(lo, hi, target)) {
    if (t >= lo - 1e-9 * (hi - lo) && t <= hi + 1e-9 * (hi - lo)) {
      layout.ticks.push_back(t);
    }
  }
  return layout;
}

// The data with a margin of kAxisMargin of its span, so that no curve runs
// along the frame; each end goes out to the next tick only where that is
// within a quarter step, so that a dip just past a tick (a swing foot 0.1
// mm under its clearance) does not cost the plot a whole step.
constexpr double kAxisMargin = 0.03;

AxisLayout SnappedLayout(double lo, double hi, int target) {
  const double pad = kAxisMargin * (hi - lo);
  lo -= pad;
  hi += pad;
  const std::vector<double> ticks = LinearTicks(lo, hi, target);
  AxisLayout layout;
  if (ticks.size() < 2) {
    layout.min = lo;
    layout.max = hi;
    layout.ticks = ticks;
    return layout;
  }
  const double quarter = 0.25 * (ticks[1] - ticks[0]);
  layout.min = lo - ticks.front() <= quarter ? ticks.front() : lo;
  layout.max = ticks.back() - hi <= quarter ? ticks.back() : hi;
  // An end that did not go out to its tick leaves fewer ticks inside:
  // a finer step then, so that at least three label the axis.
  AxisLayout inside = FreeLayout(layout.min, layout.max, target);
  if (inside.ticks.size() < 3) {
    inside = FreeLayout(layout.min, layout.max, 2 * target);
  }
  return inside;
}

}  // namespace

void SvgPlot::LayoutAxes(int marker_rows, Frame* f) const {
  AxisLayout* x = &f->x;
  AxisLayout* y = &f->y;
  Box* box = &f->box;
  *box = PlotBox(LegendRows(Legend()), marker_rows);
  double x_lo, x_hi, y_lo, y_hi;
  DataExtent(true, &x_lo, &x_hi);
  DataExtent(false, &y_lo, &y_hi);
  const int x_target = std::max(2, static_cast<int>(box->width / 80.0));
  const int y_target = std::max(2, static_cast<int>(box->height / 50.0));
  if (equal_aspect_ && !x_axis_.log && !y_axis_.log) {
    const double pad = 0.04 * std::max(x_hi - x_lo, y_hi - y_lo);
    x_lo -= pad;
    x_hi += pad;
    y_lo -= pad;
    y_hi += pad;
    const double scale =
        std::min(box->width / (x_hi - x_lo), box->height / (y_hi - y_lo));
    const double x_mid = 0.5 * (x_lo + x_hi), y_mid = 0.5 * (y_lo + y_hi);
    const double x_half = 0.5 * box->width / scale;
    const double y_half = 0.5 * box->height / scale;
    *x = FreeLayout(x_mid - x_half, x_mid + x_half, x_target);
    *y = FreeLayout(y_mid - y_half, y_mid + y_half, y_target);
    return;
  }
  const bool x_fixed = std::isfinite(x_axis_.min) && std::isfinite(x_axis_.max);
  const bool y_fixed = std::isfinite(y_axis_.min) && std::isfinite(y_axis_.max);
  *x = x_axis_.log ? LogLayout(x_lo, x_hi)
                   : (x_fixed ? FreeLayout(x_lo, x_hi, x_target)
                              : SnappedLayout(x_lo, x_hi, x_target));
  *y = y_axis_.log ? LogLayout(y_lo, y_hi)
                   : (y_fixed ? FreeLayout(y_lo, y_hi, y_target)
                              : SnappedLayout(y_lo, y_hi, y_target));
}

namespace {

bool MarkerShown(const PlotMarker& m, double lo, double hi, bool log) {
  return Usable(m.x, log) && m.x >= lo && m.x <= hi;
}

template <typename Label>
bool RowFree(const std::vector<Label>& labels, int row, double lo, double hi,
             double gap) {
  for (const Label& l : labels) {
    if (l.row == row && lo < l.hi + gap && l.lo < hi + gap) return false;
  }
  return true;
}

}  // namespace

// Each label right of its line (left of it where the box ends), in the
// lowest row where it meets no other label.
std::vector<SvgPlot::MarkerLabel> SvgPlot::PlaceMarkerLabels(
    const Frame& f) const {
  std::vector<MarkerLabel> labels;
  for (size_t i = 0; i < markers_.size(); ++i) {
    const PlotMarker& m = markers_[i];
    if (m.label.empty() || !MarkerShown(m, f.x.min, f.x.max, f.x_log)) continue;
    const double px = f.Px(m.x);
    const double width = kMarkerCharWidth * VisibleLength(m.label);
    MarkerLabel label;
    label.marker = i;
    label.start = px + 4.0 + width <= f.box.left + f.box.width;
    label.lo = label.start ? px + 4.0 : px - 4.0 - width;
    label.hi = label.lo + width;
    while (!RowFree(labels, label.row, label.lo, label.hi, kMarkerLabelGap)) {
      ++label.row;
    }
    labels.push_back(label);
  }
  for (MarkerLabel& label : labels) {
    const double px = f.Px(markers_[label.marker].x);
    label.leader = true;
    for (int row = 0; row < label.row; ++row) {
      label.leader = label.leader && RowFree(labels, row, px, px, 1.0);
    }
  }
  return labels;
}

// Where the markers fall decides the label rows, and the rows the box;
// with equal aspect the box decides the x range again, so a few passes
// settle it (one suffices otherwise).
SvgPlot::Frame SvgPlot::Layout() const {
  Frame f;
  f.x_log = x_axis_.log;
  f.y_log = y_axis_.log;
  for (int pass = 0; pass < 4; ++pass) {
    LayoutAxes(f.marker_rows, &f);
    f.labels = PlaceMarkerLabels(f);
    int needed = 0;
    for (const MarkerLabel& l : f.labels) needed = std::max(needed, l.row + 1);
    if (needed <= f.marker_rows) break;
    f.marker_rows = needed;
  }
  return f;
}

AxisLayout SvgPlot::LayoutX() const { return Layout().x; }

AxisLayout SvgPlot::LayoutY() const { return Layout().y; }

namespace {

int FigureHeight(int height, int marker_rows) {
  return height + static_cast<int>(kMarkerRowHeight * marker_rows + 0.5);
}

}  // namespace

int SvgPlot::Height() const {
  return FigureHeight(height_, Layout().marker_rows);
}

// ---------------------------------------------------------------------------
// Drawing.

void SvgPlot::RenderIntervals(const Frame& f, std::string* out) const {
  for (const PlotInterval& i : intervals_) {
    if (!Usable(i.x0, f.x_log) || !Usable(i.x1, f.x_log)) continue;
    const double a = std::clamp(f.Px(std::min(i.x0, i.x1)), f.box.left,
                                f.box.left + f.box.width);
    const double b = std::clamp(f.Px(std::max(i.x0, i.x1)), f.box.left,
                                f.box.left + f.box.width);
    *out += "<rect x=\"" + SvgNumber(a) + "\" y=\"" + SvgNumber(f.box.top) +
            "\" width=\"" + SvgNumber(b - a) + "\" height=\"" +
            SvgNumber(f.box.height) + "\"" + Attribute("fill", i.colour);
    if (i.opacity < 1.0)
      *out += " fill-opacity=\"" + SvgNumber(i.opacity) + "\"";
    *out += "/>\n";
  }
}

void SvgPlot::RenderGrid(const Frame& f, std::string* out) const {
  *out += "<g stroke=\"#e3e3e3\" stroke-width=\"1\">\n";
  for (double t : f.x.ticks) {
    const std::string px = SvgNumber(f.Px(t));
    *out += "<line x1=\"" + px + "\" y1=\"" + SvgNumber(f.box.top) +
            "\" x2=\"" + px + "\" y2=\"" + SvgNumber(f.box.top + f.box.height) +
            "\"/>\n";
  }
  for (double t : f.y.ticks) {
    const std::string py = SvgNumber(f.Py(t));
    *out += "<line x1=\"" + SvgNumber(f.box.left) + "\" y1=\"" + py +
            "\" x2=\"" + SvgNumber(f.box.left + f.box.width) + "\" y2=\"" + py +
            "\"/>\n";
  }
  *out += "</g>\n";
}

void SvgPlot::RenderSeries(const Frame& f, std::string* out) const {
  for (const PlotSeries& s : series_) {
    const size_t n = std::min(s.x.size(), s.y.size());
    std::vector<std::vector<size_t>> runs(1);
    for (size_t i = 0; i < n; ++i) {
      if (Usable(s.x[i], f.x_log) && Usable(s.y[i], f.y_log)) {
        runs.back().push_back(i);
      } else if (!runs.back().empty()) {
        runs.emplace_back();
      }
    }
    const std::string stroke =
        StrokeAttributes(s.colour, s.width, s.dash, s.opacity);
    for (const std::vector<size_t>& run : runs) {
      if (s.line && run.size() >= 2) {
        *out += "<polyline fill=\"none\"" + stroke +
                " stroke-linejoin=\"round\" stroke-linecap=\"round\" points=\"";
        for (size_t k = 0; k < run.size(); ++k) {
          *out += (k ? " " : "") + f.Point(s.x[run[k]], s.y[run[k]]);
        }
        *out += "\"/>\n";
      }
      if (s.markers) {
        *out += "<g" + Attribute("fill", s.colour) + ">";
        for (size_t i : run) {
          *out += "<circle cx=\"" + SvgNumber(f.Px(s.x[i])) + "\" cy=\"" +
                  SvgNumber(f.Py(s.y[i])) + "\" r=\"" +
                  SvgNumber(std::max(2.5, s.width + 0.5)) + "\"/>";
        }
        *out += "</g>\n";
      }
    }
  }
}

void SvgPlot::RenderAnimations(const Frame& f, std::string* out) const {
  for (const PlotAnimation& a : animations_) {
    if (a.frames_x.empty() || a.frames_x.size() != a.frames_y.size()) continue;
    std::vector<std::string> frames;
    for (size_t k = 0; k < a.frames_x.size(); ++k) {
      std::string points;
      const size_t n = std::min(a.frames_x[k].size(), a.frames_y[k].size());
      for (size_t i = 0; i < n; ++i) {
        const double x =
            Usable(a.frames_x[k][i], f.x_log) ? a.frames_x[k][i] : f.x.min;
        const double y =
            Usable(a.frames_y[k][i], f.y_log) ? a.frames_y[k][i] : f.y.min;
        points += (i ? " " : "") + f.Point(x, y);
      }
      frames.push_back(points);
    }
    *out += "<polyline fill=\"none\"" +
            StrokeAttributes(a.colour, a.width, "", 1.0) +
            " stroke-linejoin=\"round\" stroke-linecap=\"round\" points=\"" +
            frames.front() + "\">";
    if (frames.size() > 1) {
      *out += "<animate attributeName=\"points\" dur=\"" +
              Printf("%.3g", a.seconds) +
              "s\" repeatCount=\"indefinite\" values=\"";
      for (size_t k = 0; k < frames.size(); ++k) {
        *out += (k ? ";" : "") + frames[k];
      }
      *out += "\"/>";
    }
    *out += "</polyline>\n";
  }
}

void SvgPlot::RenderMarkers(const Frame& f, std::string* out) const {
  for (const PlotMarker& m : markers_) {
    if (!MarkerShown(m, f.x.min, f.x.max, f.x_log)) continue;
    const std::string px = SvgNumber(f.Px(m.x));
    *out += "<line x1=\"" + px + "\" y1=\"" + SvgNumber(f.box.top) +
            "\" x2=\"" + px + "\" y2=\"" + SvgNumber(f.box.top + f.box.height) +
            "\"" + StrokeAttributes(m.colour, 1.5, m.dash, 1.0) + "/>\n";
  }
  for (const MarkerLabel& label : f.labels) {
    const PlotMarker& m = markers_[label.marker];
    const double px = f.Px(m.x);
    const double y =
        f.box.top - kMarkerBaselineGap - kMarkerRowHeight * label.row;
    if (label.leader) {
      // Up to the middle of the label's line of text.
      *out += "<line x1=\"" + SvgNumber(px) + "\" y1=\"" +
              SvgNumber(f.box.top) + "\" x2=\"" + SvgNumber(px) + "\" y2=\"" +
              SvgNumber(y - 0.35 * kMarkerFontSize) + "\"" +
              StrokeAttributes(m.colour, 1.0, "", 1.0) + "/>\n";
    }
    *out += "<text class=\"marker-label\" x=\"" +
            SvgNumber(px + (label.start ? 4.0 : -4.0)) + "\" y=\"" +
            SvgNumber(y) + "\" font-size=\"" + SvgNumber(kMarkerFontSize) +
            "\"" + Attribute("text-anchor", label.start ? "start" : "end") +
            Attribute("fill", m.colour) + ">" +
            SvgRichText(m.label, kMarkerFontSize) + "</text>\n";
  }
}

void SvgPlot::RenderTexts(const Frame& f, std::string* out) const {
  for (const PlotText& t : texts_) {
    if (!Usable(t.x, f.x_log) || !Usable(t.y, f.y_log)) continue;
    *out += "<text x=\"" + SvgNumber(f.Px(t.x)) + "\" y=\"" +
            SvgNumber(f.Py(t.y)) + "\" font-size=\"11\"" +
            Attribute("text-anchor", t.anchor) + Attribute("fill", t.colour) +
            ">" + SvgRichText(t.text, 11.0) + "</text>\n";
  }
}

namespace {

std::string LogTickText(double value) {
  const int exponent = static_cast<int>(std::lround(std::log10(value)));
  return "10<tspan dy=\"-5\" font-size=\"9\">" + std::to_string(exponent) +
         "</tspan>";
}

}  // namespace

void SvgPlot::RenderAxes(const Frame& f, std::string* out) const {
  const Box& b = f.box;
  *out += "<rect x=\"" + SvgNumber(b.left) + "\" y=\"" + SvgNumber(b.top) +
          "\" width=\"" + SvgNumber(b.width) + "\" height=\"" +
          SvgNumber(b.height) +
          "\" fill=\"none\" stroke=\"#444444\" stroke-width=\"1\"/>\n";
  *out +=
      "<g font-size=\"" + SvgNumber(kFontSize - 1) + "\" fill=\"#333333\">\n";
  const double x_step =
      f.x.ticks.size() > 1 ? f.x.ticks[1] - f.x.ticks[0] : 1.0;
  for (double t : f.x.ticks) {
    *out += "<text x=\"" + SvgNumber(f.Px(t)) + "\" y=\"" +
            SvgNumber(b.top + b.height + 15.0) + "\" text-anchor=\"middle\">" +
            (f.x_log ? LogTickText(t) : XmlEscape(TickLabel(t, x_step))) +
            "</text>\n";
  }
  const double y_step =
      f.y.ticks.size() > 1 ? f.y.ticks[1] - f.y.ticks[0] : 1.0;
  for (double t : f.y.ticks) {
    *out += "<text x=\"" + SvgNumber(b.left - 6.0) + "\" y=\"" +
            SvgNumber(f.Py(t) + 4.0) + "\" text-anchor=\"end\">" +
            (f.y_log ? LogTickText(t) : XmlEscape(TickLabel(t, y_step))) +
            "</text>\n";
  }
  *out += "</g>\n";
  if (!x_axis_.label.empty()) {
    *out += "<text class=\"axis-label\" x=\"" +
            SvgNumber(b.left + b.width / 2) + "\" y=\"" +
            SvgNumber(b.top + b.height + 33.0) +
            "\" text-anchor=\"middle\" font-size=\"" + SvgNumber(kFontSize) +
            "\">" + SvgRichText(x_axis_.label, kFontSize) + "</text>\n";
  }
  if (!y_axis_.label.empty()) {
    const std::string cx = SvgNumber(16.0),
                      cy = SvgNumber(b.top + b.height / 2);
    *out += "<text class=\"axis-label\" x=\"" + cx + "\" y=\"" + cy +
            "\" transform=\"rotate(-90 " + cx + " " + cy +
            ")\" text-anchor=\"middle\" font-size=\"" + SvgNumber(kFontSize) +
            "\">" + SvgRichText(y_axis_.label, kFontSize) + "</text>\n";
  }
}

void SvgPlot::RenderLegend(const std::vector<LegendEntry>& legend,
                           const Box& box, std::string* out) const {
  if (legend.empty()) return;
  const double available = width_ - 24.0;
  double x = 12.0;
  double y = box.top + box.height + (x_axis_.label.empty() ? 30.0 : 48.0);
  *out += "<g class=\"legend\" font-size=\"" + SvgNumber(kFontSize) + "\">\n";
  for (const LegendEntry& e : legend) {
    const double w = EntryWidth(e.label);
    if (x > 12.0 && x - 12.0 + w > available) {
      x = 12.0;
      y += kLegendRowHeight;
    }
    if (e.band) {
      *out += "<rect x=\"" + SvgNumber(x) + "\" y=\"" + SvgNumber(y - 9.0) +
              "\" width=\"" + SvgNumber(kLegendSwatch) +
              "\" height=\"12\" stroke=\"#bbbbbb\"" +
              Attribute("fill", e.colour);
      if (e.opacity < 1.0)
        *out += " fill-opacity=\"" + SvgNumber(e.opacity) + "\"";
      *out += "/>";
    } else if (e.marker) {
      *out += "<circle cx=\"" + SvgNumber(x + kLegendSwatch / 2) + "\" cy=\"" +
              SvgNumber(y - 3.0) + "\" r=\"3\"" + Attribute("fill", e.colour) +
              "/>";
    } else {
      *out += "<line x1=\"" + SvgNumber(x) + "\" y1=\"" + SvgNumber(y - 3.0) +
              "\" x2=\"" + SvgNumber(x + kLegendSwatch) + "\" y2=\"" +
              SvgNumber(y - 3.0) + "\"" +
              StrokeAttributes(e.colour, std::min(e.width, 3.0), e.dash,
                               e.opacity) +
              "/>";
    }
    *out += "<text x=\"" + SvgNumber(x + kLegendSwatch + 6.0) + "\" y=\"" +
            SvgNumber(y + 1.0) + "\">" + SvgRichText(e.label, kFontSize) +
            "</text>\n";
    x += w;
  }
  *out += "</g>\n";
}

std::string SvgPlot::Render() const {
  const Frame f = Layout();
  const std::string height =
      std::to_string(FigureHeight(height_, f.marker_rows));
  const std::string clip = XmlEscape(id_) + "-clip";
  std::string out;
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"figure" +
         (css_class_.empty() ? std::string() : " " + XmlEscape(css_class_)) +
         "\"" + Attribute("id", id_) + " width=\"" + std::to_string(width_) +
         "\" height=\"" + height + "\" viewBox=\"0 0 " +
         std::to_string(width_) + " " + height +
         "\" font-family=\"Helvetica, Arial, sans-serif\" role=\"img\"" +
         (id_.empty() ? "" : Attribute("aria-labelledby", id_ + "-title")) +
         ">\n";
  // One image to a screen reader, named by its title, not a list of ticks.
  out += "<title" + (id_.empty() ? "" : Attribute("id", id_ + "-title")) + ">" +
         XmlEscape(title_.empty() ? id_ : PlainText(title_)) + "</title>\n";
  out += "<defs><clipPath id=\"" + clip + "\"><rect x=\"" +
         SvgNumber(f.box.left) + "\" y=\"" + SvgNumber(f.box.top) +
         "\" width=\"" + SvgNumber(f.box.width) + "\" height=\"" +
         SvgNumber(f.box.height) + "\"/></clipPath></defs>\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  if (!title_.empty()) {
    out += "<text class=\"plot-title\" x=\"" + SvgNumber(f.box.left) +
           "\" y=\"20\" font-size=\"14\" font-weight=\"bold\">" +
           SvgRichText(title_, 14.0) + "</text>\n";
  }
  out += "<g clip-path=\"url(#" + clip + ")\">\n";
  RenderIntervals(f, &out);
  RenderGrid(f, &out);
  RenderSeries(f, &out);
  RenderAnimations(f, &out);
  RenderTexts(f, &out);
  out += "</g>\n";
  RenderMarkers(f, &out);
  RenderAxes(f, &out);
  RenderLegend(Legend(), f.box, &out);
  out += "</svg>\n";
  return out;
}

}  // namespace walkopt
