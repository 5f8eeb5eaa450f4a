// svg_plot.hpp - SvgPlot, a small line-chart writer producing standalone SVG
// 1.1 with no dependency: title, axes with ticks and labels, legend, lines
// (polylines), shaded bands (mean +- sd), dashed reference lines and text
// labels placed in data coordinates; an equal-aspect mode draws stick
// figures to scale. No paper equation; it draws the figures of
// docs/reproducing.md (the paper's Figs. 7 and 9-11).
//
// Output structure (relied on by the tests and by anyone post-processing the
// figures): the root <svg> has a viewBox and a <title>; every series is one
// <polyline class="series" data-series="LABEL"> with one "x,y" pair per data
// point, in order; its band, if any, is one <path class="band"
// data-series="LABEL">; the legend is a <g class="legend"> with one <text>
// per labelled series. Coordinates are written with two decimals.
//
// Thread safety: one thread per object; render() is const.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "aegsbfn/core/error.hpp"

namespace aegsbfn::tools {

/// One line of a plot, with an optional band between lower and upper.
struct SvgSeries {
  std::string label;  ///< legend text; empty = not in the legend
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> lower;  ///< band, same length as x, or empty
  std::vector<double> upper;
  std::string color = "#1f77b4";
  double width = 1.6;  ///< stroke width, px
  bool dashed = false;
  double opacity = 1.0;
};

class SvgPlot {
 public:
  struct Options {
    double width = 760;   ///< px
    double height = 460;  ///< px
    std::string title;
    std::string xLabel;  ///< with units, e.g. "trial"
    std::string yLabel;  ///< with units, e.g. "chest height (m)"
    std::optional<double> xMin, xMax, yMin, yMax;
    bool equalAspect = false;  ///< one data unit is as long on both axes
  };

  /// A colour per index, cycling through a palette readable on white.
  [[nodiscard]] static std::string color(std::size_t i) {
    static constexpr const char* palette[] = {"#1f5fb4", "#d2451e", "#2c9c3a", "#8e44ad",
                                              "#b8860b", "#17a2b8", "#7f7f7f", "#e377c2"};
    return palette[i % (sizeof palette / sizeof palette[0])];
  }

  explicit SvgPlot(Options o) : opt_(std::move(o)) {
    ProblemList p("SvgPlot");
    p.requirePositive("width", opt_.width);
    p.requirePositive("height", opt_.height);
    if (opt_.title.empty()) p.add("title must not be empty");
    if (opt_.xLabel.empty() || opt_.yLabel.empty()) p.add("both axis labels are required");
    p.throwIfAny();
  }

  /// Adds a series. Throws std::invalid_argument when lengths differ or a
  /// value is not finite.
  void add(SvgSeries s) {
    ProblemList p(concat("SvgPlot::add('", s.label, "')"));
    if (s.x.size() != s.y.size()) p.add("x has ", s.x.size(), " points, y ", s.y.size());
    if (!s.lower.empty() || !s.upper.empty())
      if (s.lower.size() != s.x.size() || s.upper.size() != s.x.size())
        p.add("band needs ", s.x.size(), " lower and upper values, got ", s.lower.size(), " and ",
              s.upper.size());
    for (const auto* v : {&s.x, &s.y, &s.lower, &s.upper})
      for (const double d : *v)
        if (!std::isfinite(d)) {
          p.add("a value is not finite: ", d);
          break;
        }
    p.throwIfAny();
    series_.push_back(std::move(s));
  }

  /// A horizontal dashed line across the plot at y, labelled at its right end.
  void addHorizontalLine(double y, std::string label) { hlines_.push_back({y, std::move(label)}); }

  /// A text label centred at (x, y) in data coordinates.
  void addText(double x, double y, std::string text) { texts_.push_back({x, y, std::move(text)}); }

  /// A note printed under the plot area (e.g. "mean +- sd over 20 seeds").
  void setNote(std::string note) { note_ = std::move(note); }

  [[nodiscard]] std::size_t seriesCount() const noexcept { return series_.size(); }

  [[nodiscard]] std::string render() const {
    const Frame f = frame();
    std::ostringstream o;
    o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(opt_.width)
      << "\" height=\"" << num(opt_.height) << "\" viewBox=\"0 0 " << num(opt_.width) << ' '
      << num(opt_.height) << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
      << "<title>" << escape(opt_.title) << "</title>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text class=\"title\" x=\"" << num(opt_.width / 2) << "\" y=\"22\" text-anchor=\"middle\""
      << " font-size=\"15\">" << escape(opt_.title) << "</text>\n";
    axes(o, f);
    o << "<g class=\"data\">\n";
    for (const auto& s : series_) {
      if (s.lower.empty() || s.x.empty()) continue;
      o << "<path class=\"band\" data-series=\"" << escape(s.label) << "\" fill=\""
        << lighter(s.color) << "\" opacity=\"0.55\" stroke=\"none\" d=\"";
      for (std::size_t i = 0; i < s.x.size(); ++i)
        o << (i ? " L" : "M") << num(f.px(s.x[i])) << ',' << num(f.py(s.upper[i]));
      for (std::size_t i = s.x.size(); i-- > 0;)
        o << " L" << num(f.px(s.x[i])) << ',' << num(f.py(s.lower[i]));
      o << " Z\"/>\n";
    }
    for (const auto& h : hlines_)
      o << "<line class=\"reference\" x1=\"" << num(f.left) << "\" x2=\"" << num(f.right)
        << "\" y1=\"" << num(f.py(h.y)) << "\" y2=\"" << num(f.py(h.y))
        << "\" stroke=\"#555\" stroke-width=\"1\" stroke-dasharray=\"6,4\"/>\n";
    for (const auto& s : series_) {
      o << "<polyline class=\"series\" data-series=\"" << escape(s.label)
        << "\" fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"" << num(s.width)
        << "\" stroke-linejoin=\"round\"";
      if (s.opacity < 1.0) o << " stroke-opacity=\"" << num(s.opacity) << '"';
      if (s.dashed) o << " stroke-dasharray=\"5,3\"";
      o << " points=\"";
      for (std::size_t i = 0; i < s.x.size(); ++i)
        o << (i ? " " : "") << num(f.px(s.x[i])) << ',' << num(f.py(s.y[i]));
      o << "\"/>\n";
    }
    o << "</g>\n";
    for (const auto& h : hlines_)
      o << "<text class=\"reference-label\" x=\"" << num(f.right - 4) << "\" y=\""
        << num(f.py(h.y) - 4) << "\" text-anchor=\"end\" fill=\"#555\">" << escape(h.label)
        << "</text>\n";
    for (const auto& t : texts_)
      o << "<text class=\"label\" x=\"" << num(f.px(t.x)) << "\" y=\"" << num(f.py(t.y))
        << "\" text-anchor=\"middle\">" << escape(t.text) << "</text>\n";
    legend(o, f);
    if (!note_.empty())
      o << "<text class=\"note\" x=\"" << num(f.left) << "\" y=\"" << num(opt_.height - 6)
        << "\" font-size=\"10\" fill=\"#555\">" << escape(note_) << "</text>\n";
    o << "</svg>\n";
    return o.str();
  }

  /// Writes render() to a file; throws std::runtime_error naming it on failure.
  void write(const std::string& path) const {
    std::ofstream out(path, std::ios::binary);
    out << render();
    if (!out) throw std::runtime_error(concat(path, ": cannot write"));
  }

  /// XML-escapes text for element content and attribute values.
  [[nodiscard]] static std::string escape(std::string_view s) {
    std::string out;
    for (const char c : s) {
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
          out += "&apos;";
          break;
        default:
          out += c;
      }
    }
    return out;
  }

 private:
  struct HLine {
    double y;
    std::string label;
  };
  struct Text {
    double x, y;
    std::string text;
  };
  struct Frame {
    double left, right, top, bottom;
    double x0, x1, y0, y1;
    // Pixel coordinates, clamped to the plot area.
    [[nodiscard]] double px(double x) const {
      return std::clamp(left + (x - x0) / (x1 - x0) * (right - left), left, right);
    }
    [[nodiscard]] double py(double y) const {
      return std::clamp(bottom - (y - y0) / (y1 - y0) * (bottom - top), top, bottom);
    }
  };

  Options opt_;
  std::vector<SvgSeries> series_;
  std::vector<HLine> hlines_;
  std::vector<Text> texts_;
  std::string note_;

  /// "#rrggbb" blended 70% towards white (band fill; other strings unchanged).
  [[nodiscard]] static std::string lighter(const std::string& c) {
    if (c.size() != 7 || c[0] != '#') return c;
    std::string out = "#";
    char buf[3];
    for (int i = 0; i < 3; ++i) {
      const int v = std::stoi(c.substr(1 + 2 * i, 2), nullptr, 16);
      std::snprintf(buf, sizeof buf, "%02x", v + (255 - v) * 7 / 10);
      out += buf;
    }
    return out;
  }

  [[nodiscard]] static std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return std::string(buf) == "-0.00" ? "0.00" : buf;
  }

  /// A 1-2-5 step giving about `target` intervals over span.
  [[nodiscard]] static double niceStep(double span, int target) {
    const double raw = span / target;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0})
      if (m * mag >= raw) return m * mag;
    return 10 * mag;
  }

  [[nodiscard]] Frame frame() const {
    const double lw = legendWidth();
    Frame f{72, opt_.width - 18 - (lw > 0 ? lw + 12 : 0), 38, opt_.height - 58, 0, 0, 0, 0};
    double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
    for (const auto& s : series_) {
      for (const double x : s.x) {
        xlo = std::min(xlo, x);
        xhi = std::max(xhi, x);
      }
      for (const auto* v : {&s.y, &s.lower, &s.upper})
        for (const double y : *v) {
          ylo = std::min(ylo, y);
          yhi = std::max(yhi, y);
        }
    }
    for (const auto& h : hlines_) {
      ylo = std::min(ylo, h.y);
      yhi = std::max(yhi, h.y);
    }
    for (const auto& t : texts_) {
      xlo = std::min(xlo, t.x);
      xhi = std::max(xhi, t.x);
      ylo = std::min(ylo, t.y);
      yhi = std::max(yhi, t.y);
    }
    if (!std::isfinite(xlo)) xlo = 0, xhi = 1;
    if (!std::isfinite(ylo)) ylo = 0, yhi = 1;
    if (opt_.xMin) xlo = *opt_.xMin;
    if (opt_.xMax) xhi = *opt_.xMax;
    if (opt_.yMin) ylo = *opt_.yMin;
    if (opt_.yMax) yhi = *opt_.yMax;
    if (xhi <= xlo) xlo -= 0.5, xhi += 0.5;
    if (yhi <= ylo) ylo -= 0.5, yhi += 0.5;
    const double pad = 0.05 * (yhi - ylo);
    if (!opt_.yMin) ylo -= pad;
    if (!opt_.yMax) yhi += pad;
    if (opt_.equalAspect) {
      const double sx = (f.right - f.left) / (xhi - xlo), sy = (f.bottom - f.top) / (yhi - ylo);
      const double s = std::min(sx, sy);
      const double cx = 0.5 * (xlo + xhi), cy = 0.5 * (ylo + yhi);
      const double hx = 0.5 * (f.right - f.left) / s, hy = 0.5 * (f.bottom - f.top) / s;
      xlo = cx - hx, xhi = cx + hx, ylo = cy - hy, yhi = cy + hy;
    }
    f.x0 = xlo, f.x1 = xhi, f.y0 = ylo, f.y1 = yhi;
    return f;
  }

  static void ticks(double lo, double hi, int target, std::vector<double>& at, int& digits) {
    const double step = niceStep(hi - lo, target);
    digits = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    if (std::fabs(step * std::pow(10.0, digits) - std::round(step * std::pow(10.0, digits))) > 1e-6)
      ++digits;  // steps like 2.5
    for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
      at.push_back(std::fabs(t) < 1e-12 * step ? 0.0 : t);
  }

  void axes(std::ostringstream& o, const Frame& f) const {
    o << "<g class=\"axes\" stroke=\"#222\" stroke-width=\"1\">\n"
      << "<rect x=\"" << num(f.left) << "\" y=\"" << num(f.top) << "\" width=\""
      << num(f.right - f.left) << "\" height=\"" << num(f.bottom - f.top) << "\" fill=\"none\"/>\n";
    std::vector<double> xt, yt;
    int xd = 0, yd = 0;
    ticks(f.x0, f.x1, 8, xt, xd);
    ticks(f.y0, f.y1, 6, yt, yd);
    for (const double t : xt)
      o << "<line x1=\"" << num(f.px(t)) << "\" x2=\"" << num(f.px(t)) << "\" y1=\""
        << num(f.bottom) << "\" y2=\"" << num(f.bottom + 5) << "\"/>\n";
    for (const double t : yt)
      o << "<line x1=\"" << num(f.left - 5) << "\" x2=\"" << num(f.left) << "\" y1=\""
        << num(f.py(t)) << "\" y2=\"" << num(f.py(t)) << "\"/>\n";
    o << "</g>\n<g class=\"tick-labels\" fill=\"#222\">\n";
    char buf[64];
    for (const double t : xt) {
      std::snprintf(buf, sizeof buf, "%.*f", xd, t);
      o << "<text x=\"" << num(f.px(t)) << "\" y=\"" << num(f.bottom + 18)
        << "\" text-anchor=\"middle\">" << buf << "</text>\n";
    }
    for (const double t : yt) {
      std::snprintf(buf, sizeof buf, "%.*f", yd, t);
      o << "<text x=\"" << num(f.left - 8) << "\" y=\"" << num(f.py(t) + 4)
        << "\" text-anchor=\"end\">" << buf << "</text>\n";
    }
    o << "</g>\n"
      << "<text class=\"x-label\" x=\"" << num(0.5 * (f.left + f.right)) << "\" y=\""
      << num(f.bottom + 38) << "\" text-anchor=\"middle\" font-size=\"13\">" << escape(opt_.xLabel)
      << "</text>\n"
      << "<text class=\"y-label\" transform=\"translate(18," << num(0.5 * (f.top + f.bottom))
      << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"13\">" << escape(opt_.yLabel)
      << "</text>\n";
  }

  /// The first series of each distinct non-empty label.
  [[nodiscard]] std::vector<const SvgSeries*> legendEntries() const {
    std::vector<const SvgSeries*> shown;
    for (const auto& s : series_) {
      if (s.label.empty()) continue;
      bool seen = false;
      for (const auto* t : shown) seen = seen || t->label == s.label;
      if (!seen) shown.push_back(&s);
    }
    return shown;
  }

  /// Legend box width, px (0 without entries); it sits right of the plot area.
  [[nodiscard]] double legendWidth() const {
    std::size_t longest = 0;
    const auto shown = legendEntries();
    for (const auto* s : shown) longest = std::max(longest, s->label.size());
    return shown.empty() ? 0.0 : 40 + 6.8 * static_cast<double>(longest);
  }

  void legend(std::ostringstream& o, const Frame& f) const {
    const auto shown = legendEntries();
    const double w = legendWidth(), h = 8 + 18.0 * static_cast<double>(shown.size());
    const double x = f.right + 12, y = f.top;
    o << "<g class=\"legend\">\n";
    if (!shown.empty())
      o << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w)
        << "\" height=\"" << num(h)
        << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n";
    for (std::size_t i = 0; i < shown.size(); ++i) {
      const double ly = y + 16 + 18.0 * i;
      o << "<line x1=\"" << num(x + 6) << "\" x2=\"" << num(x + 28) << "\" y1=\"" << num(ly - 4)
        << "\" y2=\"" << num(ly - 4) << "\" stroke=\"" << shown[i]->color
        << "\" stroke-width=\"2.5\"" << (shown[i]->dashed ? " stroke-dasharray=\"5,3\"" : "")
        << "/>\n<text x=\"" << num(x + 34) << "\" y=\"" << num(ly) << "\">"
        << escape(shown[i]->label) << "</text>\n";
    }
    o << "</g>\n";
  }
};

}  // namespace aegsbfn::tools
