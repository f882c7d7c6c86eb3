#pragma once
/// @file
/// @brief Self-contained SVG figures of a test, drawn like the paper's: the complete
/// stress-strain curve (Fig 9), the crack maps before and after the peak (Fig 10, 12), the
/// local stress-strain curves of the nine regions (Fig 13-14), and a generic line plot for
/// docs and benchmarks. Each function returns the whole document as a string; nothing here
/// touches a file (write it with write_file_atomically, atomic_file.hpp).
///
/// The documents use only basic SVG 1.1 (rect, line, polyline, circle, text, g, clipPath, use)
/// and render the same in browsers, librsvg (`rsvg-convert -o fig.png fig.svg`) and Inkscape.
/// Text is sized for the DejaVu Sans / Helvetica family; widths of legends are estimated from
/// the character count, as a plotting library without a font engine must.

#include "rockdem/bond/crack.hpp"
#include "rockdem/core/error.hpp"
#include "rockdem/core/types.hpp"
#include "rockdem/io/xml.hpp"
#include "rockdem/measure/curve.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace rockdem::io {

/// @brief One named line of xy_svg.
struct xy_series {
  std::string name;          ///< legend text; empty: not in the legend
  std::vector<double> x, y;  ///< the points, same length; a non-finite value breaks the line
  std::string colour;        ///< CSS colour; empty: the next colour of the palette
  bool dashed = false;
  bool markers = false;  ///< a dot at every point (for few points, e.g. a convergence plot)
};

/// @brief Labels and axes of xy_svg.
struct xy_plot {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;  ///< decades; points <= 0 on a log axis are left out
  double width = 720, height = 480;   ///< px
};

namespace detail::svg {

inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr const char* font_family = "DejaVu Sans, Helvetica, Arial, sans-serif";
inline constexpr const char* ink = "#222222";        // titles, frame
inline constexpr const char* ink_light = "#555555";  // tick labels, notes
inline constexpr const char* axial_colour = "#1f5fa8";
inline constexpr const char* radial_colour = "#d1495b";
inline constexpr const char* tensile_colour = "#c0392b";
inline constexpr const char* shear_colour = "#1f5fa8";
// Tableau 10 without its grey (grey is kept for reference lines).
inline constexpr std::array<const char*, 9> palette = {"#1f77b4", "#ff7f0e", "#2ca02c",
                                                       "#d62728", "#9467bd", "#8c564b",
                                                       "#e377c2", "#bcbd22", "#17becf"};
inline constexpr double pa_per_mpa = 1e6;
inline constexpr double percent = 100.0;

// ---- text ---------------------------------------------------------------------------------

/// Fixed-point with `decimals` digits, trailing zeros trimmed, never "-0": drawing coordinates.
inline void num(std::string& out, double v, int decimals = 2) {
  if (!std::isfinite(v)) v = 0;
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (res.ec != std::errc()) {  // |v| far beyond any drawing: fall back to the shortest form
    res = std::to_chars(buf, buf + sizeof buf, v);
  } else if (decimals > 0) {
    while (res.ptr[-1] == '0') --res.ptr;
    if (res.ptr[-1] == '.') --res.ptr;
  }
  std::string_view s(buf, static_cast<std::size_t>(res.ptr - buf));
  if (s == "-0") s = "0";
  out += s;
}
inline std::string num(double v, int decimals = 2) {
  std::string s;
  num(s, v, decimals);
  return s;
}

/// Fixed-point with exactly `decimals` digits and a typographic minus: labels.
inline std::string fixed(double v, int decimals) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  std::string s(buf, res.ec == std::errc() ? res.ptr : buf);
  if (s.empty()) return "?";
  if (s[0] == '-') {
    if (s.find_first_not_of("-0.") == std::string::npos) return s.substr(1);  // "-0.00"
    s.replace(0, 1, "\xE2\x88\x92");                                          // U+2212 MINUS SIGN
  }
  return s;
}

/// `sig` significant digits, no exponent for ordinary magnitudes: legend values.
inline std::string significant(double v, int sig) {
  if (v == 0 || !std::isfinite(v)) return fixed(v, 0);
  const int mag = static_cast<int>(std::floor(std::log10(std::abs(v))));
  return fixed(v, std::clamp(sig - 1 - mag, 0, 12));
}

/// XML character data or attribute value (xml.hpp).
inline std::string escape(std::string_view s) { return xml_escaped(s); }

/// Estimated width of a line of text, px: code points times the mean advance of DejaVu Sans
/// (0.57 em; Helvetica is narrower, so boxes err on the roomy side).
inline double text_width(std::string_view s, double font_size) {
  std::size_t glyphs = 0;
  for (const char c : s) glyphs += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return 0.57 * font_size * static_cast<double>(glyphs);
}

struct pt {
  double x, y;
};
using polyline_px = std::vector<pt>;  // a NaN point breaks the line

inline void attr(std::string& out, const char* name, double v) {
  out += ' ';
  out += name;
  out += "=\"";
  num(out, v);
  out += '"';
}

inline void text(std::string& out, double x, double y, std::string_view content, double size,
                 const char* anchor = "start", const char* fill = ink,
                 std::string_view extra = {}) {
  out += "<text";
  attr(out, "x", x);
  attr(out, "y", y);
  out += " font-size=\"";
  num(out, size);
  out += "\" text-anchor=\"";
  out += anchor;
  out += "\" fill=\"";
  out += fill;
  out += '"';
  if (!extra.empty()) {
    out += ' ';
    out += extra;
  }
  out += '>';
  out += content;  // already escaped (it may hold a <tspan>)
  out += "</text>\n";
}

inline void line(std::string& out, double x1, double y1, double x2, double y2) {
  out += "<line";
  attr(out, "x1", x1);
  attr(out, "y1", y1);
  attr(out, "x2", x2);
  attr(out, "y2", y2);
  out += "/>\n";
}

inline void circle(std::string& out, double cx, double cy, double r) {
  out += "<circle";
  attr(out, "cx", cx);
  attr(out, "cy", cy);
  attr(out, "r", r);
  out += "/>\n";
}

inline void open_document(std::string& out, double w, double h, std::string_view title) {
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\"";
  attr(out, "width", w);
  attr(out, "height", h);
  out += " viewBox=\"0 0 " + num(w) + ' ' + num(h) + "\" font-family=\"" + font_family + "\">\n";
  out += "<title>" + escape(title) + "</title>\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  if (!title.empty())
    text(out, w / 2, 30, escape(title), 17, "middle", ink, "font-weight=\"bold\"");
}

inline void close_document(std::string& out) { out += "</svg>\n"; }

// ---- scales and ticks ---------------------------------------------------------------------

struct tick {
  double value;
  std::string label;  // SVG markup, empty for an unlabelled tick
  bool major = true;  // grid line and long tick; minor: fainter and shorter (log axes)
  double width = 0;   // estimated width of the label, px at 12 px
};

struct scale {
  double lo = 0, hi = 1;
  bool log = false;
  bool minor_grid = true;  // grid lines at minor ticks too (off for many decades: too busy)
  std::vector<tick> ticks;
  // log_scale makes lo > 0 whenever log is set; cppcheck sees only the default lo = 0.
  // cppcheck-suppress invalidFunctionArg
  double t(double v) const { return log ? std::log10(v) : v; }
  double frac(double v) const { return (t(v) - t(lo)) / (t(hi) - t(lo)); }
  bool contains(double v) const { return v >= lo && v <= hi && (!log || v > 0); }
};

/// The smallest and largest finite values seen (positive ones only when `positive`).
struct extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  bool positive = false;
  void add(double v) {
    if (!std::isfinite(v) || (positive && !(v > 0))) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

/// A step of 1, 2, 2.5 or 5 times a power of ten giving about `target` intervals.
inline double nice_step(double range, int target) {
  const double raw = range / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1.0 : m < 2.25 ? 2.0 : m < 3.5 ? 2.5 : m < 7.5 ? 5.0 : 10.0) * p;
}

/// Decimals needed to write every multiple of `step` exactly.
inline int decimals_of(double step) {
  for (int d = 0; d < 12; ++d) {
    const double s = step * std::pow(10.0, d);
    if (std::abs(s - std::round(s)) < 1e-6 * std::max(1.0, s)) return d;
  }
  return 12;
}

/// A linear axis over [lo, hi] with ticks at a round step. An end is widened to the next tick
/// when that costs at most `snap` of the range (an axis from 0 to 200 rather than to 194.4),
/// else kept, so that a range is not padded by most of a step unless asked (snap = 1).
inline scale linear_scale(double lo, double hi, int target = 6, double snap = 0.05) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (!(hi > lo)) {
    const double d = lo != 0 ? 0.1 * std::abs(lo) : 1.0;
    lo -= d;
    hi += d;
  }
  const double step = nice_step(hi - lo, target);
  const double eps = 1e-9 * step;
  const double range = hi - lo;
  const double lo_tick = std::floor(lo / step + 1e-9) * step;
  const double hi_tick = std::ceil(hi / step - 1e-9) * step;
  scale s;
  s.lo = lo - lo_tick <= snap * range ? lo_tick : lo;
  s.hi = hi_tick - hi <= snap * range ? hi_tick : hi;
  const int dec = decimals_of(step);
  const double first = std::ceil(s.lo / step - 1e-9) * step;
  const auto n = static_cast<long>(std::floor((s.hi - first) / step + 1e-9));
  for (long k = 0; k <= n; ++k) {
    double v = first + static_cast<double>(k) * step;
    if (std::abs(v) < eps) v = 0;
    const std::string label = fixed(v, dec);
    s.ticks.push_back({v, escape(label), true, text_width(label, 12)});
  }
  return s;
}

/// 10^k as a label: plain decimals for 0.001 .. 10000, else 10 with a superscript exponent.
inline tick decade_tick(int k) {
  const double v = std::pow(10.0, k);
  if (k >= -3 && k <= 4) {
    const std::string label = fixed(v, std::max(0, -k));
    return {v, label, true, text_width(label, 12)};
  }
  const std::string e = fixed(k, 0);
  return {v, "10<tspan dy=\"-6\" font-size=\"9\">" + e + "</tspan>", true,
          text_width("10", 12) + text_width(e, 9)};
}

/// A log axis over whole decades containing [lo, hi] (both > 0).
inline scale log_scale(double lo, double hi) {
  if (!(lo > 0) || !std::isfinite(lo)) lo = 1;
  if (!(hi > lo) || !std::isfinite(hi)) hi = 10 * lo;
  int k0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  int k1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  if (k1 <= k0) k1 = k0 + 1;
  scale s;
  s.log = true;
  s.lo = std::pow(10.0, k0);
  s.hi = std::pow(10.0, k1);
  const int decades = k1 - k0;
  s.minor_grid = decades <= 6;
  const int every = std::max(1, (decades + 7) / 8);  // at most about 8 labelled decades
  for (int k = k0; k <= k1; ++k) {
    const double p = std::pow(10.0, k);
    tick t = decade_tick(k);
    if ((k - k0) % every != 0) t.label.clear(), t.width = 0;
    s.ticks.push_back(t);
    if (k == k1) break;
    for (int m = 2; m <= 9; ++m) {
      // Within one or two decades label 2 and 5 too, or the axis has only two numbers.
      const bool labelled = decades <= 2 && (m == 2 || m == 5);
      const std::string label = labelled ? fixed(m * p, std::max(0, -k)) : std::string();
      s.ticks.push_back({m * p, label, false, text_width(label, 12)});
    }
  }
  return s;
}

// ---- frames ---------------------------------------------------------------------------------

struct frame {
  double left, top, width, height;  // the plot area, px
  scale x, y;
  double px(double v) const { return left + x.frac(v) * width; }
  double py(double v) const { return top + (1.0 - y.frac(v)) * height; }
  double right() const { return left + width; }
  double bottom() const { return top + height; }
};

/// Grid, frame, ticks, tick labels and axis labels; defines clipPath `clip_id` (plot area).
inline void draw_axes(std::string& out, const frame& f, std::string_view x_label,
                      std::string_view y_label, std::string_view clip_id) {
  out += "<defs><clipPath id=\"";
  out += clip_id;
  out += "\"><rect";
  attr(out, "x", f.left);
  attr(out, "y", f.top);
  attr(out, "width", f.width);
  attr(out, "height", f.height);
  out += "/></clipPath></defs>\n";

  // Grid: major lines light grey, minor (log axes) lighter still.
  for (const bool major : {false, true}) {
    out += major ? "<g class=\"grid\" stroke=\"#e3e3e3\" stroke-width=\"1\">\n"
                 : "<g class=\"grid minor\" stroke=\"#f1f1f1\" stroke-width=\"1\">\n";
    for (const auto& t : f.x.ticks)
      if (t.major == major && (major || f.x.minor_grid)) {
        const double x = f.px(t.value);
        if (x > f.left + 0.5 && x < f.right() - 0.5) line(out, x, f.top, x, f.bottom());
      }
    for (const auto& t : f.y.ticks)
      if (t.major == major && (major || f.y.minor_grid)) {
        const double y = f.py(t.value);
        if (y > f.top + 0.5 && y < f.bottom() - 0.5) line(out, f.left, y, f.right(), y);
      }
    out += "</g>\n";
  }

  // Frame and outward ticks.
  out += "<g class=\"axes\" stroke=\"#333333\" stroke-width=\"1\" fill=\"none\">\n<rect";
  attr(out, "x", f.left);
  attr(out, "y", f.top);
  attr(out, "width", f.width);
  attr(out, "height", f.height);
  out += "/>\n";
  for (const auto& t : f.x.ticks) {
    const double x = f.px(t.value);
    line(out, x, f.bottom(), x, f.bottom() + (t.major ? 5 : 3));
  }
  for (const auto& t : f.y.ticks) {
    const double y = f.py(t.value);
    line(out, f.left, y, f.left - (t.major ? 5 : 3), y);
  }
  out += "</g>\n";

  // Tick labels.
  double y_label_width = 0;
  for (const auto& t : f.x.ticks)
    if (!t.label.empty())
      text(out, f.px(t.value), f.bottom() + 19, t.label, 12, "middle", ink_light);
  for (const auto& t : f.y.ticks)
    if (!t.label.empty()) {
      text(out, f.left - 8, f.py(t.value) + 4.2, t.label, 12, "end", ink_light);
      y_label_width = std::max(y_label_width, t.width);
    }

  // Axis labels.
  if (!x_label.empty())
    text(out, f.left + f.width / 2, f.bottom() + 44, escape(x_label), 14, "middle");
  if (!y_label.empty()) {
    const double x = f.left - y_label_width - 22;
    const double y = f.top + f.height / 2;
    text(out, x, y, escape(y_label), 14, "middle", ink,
         "transform=\"rotate(-90 " + num(x) + ' ' + num(y) + ")\"");
  }
}

/// Data to pixels; points off a log axis (<= 0) and non-finite points become breaks.
inline polyline_px to_pixels(const frame& f, const std::vector<double>& xs,
                             const std::vector<double>& ys) {
  polyline_px p;
  const std::size_t n = std::min(xs.size(), ys.size());
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = xs[i], y = ys[i];
    const bool ok =
        std::isfinite(x) && std::isfinite(y) && (!f.x.log || x > 0) && (!f.y.log || y > 0);
    p.push_back(ok ? pt{f.px(x), f.py(y)} : pt{nan, nan});
  }
  return p;
}

/// Drop points closer than half a pixel (in x and y) to the last one kept: a run of 10^5
/// recorded points would otherwise make a multi-megabyte figure that looks the same.
inline polyline_px decimate(const polyline_px& p) {
  polyline_px q;
  q.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const pt& a = p[i];
    const bool is_break = std::isnan(a.x);
    const bool last_of_run = i + 1 == p.size() || std::isnan(p[i + 1].x);
    if (is_break || q.empty() || std::isnan(q.back().x) || last_of_run ||
        std::abs(a.x - q.back().x) >= 0.5 || std::abs(a.y - q.back().y) >= 0.5)
      if (!(is_break && (q.empty() || std::isnan(q.back().x)))) q.push_back(a);
  }
  return q;
}

struct style {
  std::string colour = ink;
  double width = 2.0;
  std::string dash;  // stroke-dasharray, empty for solid
  int marker = 0;    // 0 none, 1 filled circle, 2 open circle
  bool line = true;
};

/// One <polyline> per unbroken run, clipped to the plot area, markers at the kept points.
inline void draw_series(std::string& out, const polyline_px& p, const style& s,
                        std::string_view clip_id) {
  const polyline_px q = decimate(p);
  out += "<g clip-path=\"url(#";
  out += clip_id;
  out += ")\">\n";
  if (s.line) {
    std::string points;
    std::size_t run = 0;
    const auto flush = [&] {
      if (run >= 2) {
        out += "<polyline fill=\"none\" stroke=\"" + s.colour + "\" stroke-width=\"" +
               num(s.width) + "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
        if (!s.dash.empty()) out += " stroke-dasharray=\"" + s.dash + '"';
        out += " points=\"" + points + "\"/>\n";
      }
      points.clear();
      run = 0;
    };
    for (const pt& a : q) {
      if (std::isnan(a.x)) {
        flush();
        continue;
      }
      if (run > 0) points += ' ';
      num(points, a.x);
      points += ',';
      num(points, a.y);
      ++run;
    }
    flush();
  }
  if (s.marker != 0) {
    out += s.marker == 1
               ? "<g fill=\"" + s.colour + "\" stroke=\"#ffffff\" stroke-width=\"0.8\">\n"
               : "<g fill=\"#ffffff\" stroke=\"" + s.colour + "\" stroke-width=\"1.5\">\n";
    for (const pt& a : p)  // every point, not the decimated ones: markers are for few points
      if (!std::isnan(a.x)) circle(out, a.x, a.y, 3.5);
    out += "</g>\n";
  }
  out += "</g>\n";
}

// ---- legends --------------------------------------------------------------------------------

struct legend_item {
  std::string label;  // plain text
  style st;
};

inline constexpr double legend_row = 20, legend_pad = 9, legend_sample = 30, legend_font = 12.5;

inline pt legend_size(const std::vector<legend_item>& items) {
  double w = 0;
  for (const auto& it : items) w = std::max(w, text_width(it.label, legend_font));
  return {2 * legend_pad + legend_sample + 8 + w,
          2 * legend_pad + legend_row * static_cast<double>(items.size()) - 4};
}

inline void draw_legend(std::string& out, const std::vector<legend_item>& items, double x,
                        double y) {
  const pt size = legend_size(items);
  out += "<g class=\"legend\">\n<rect";
  attr(out, "x", x);
  attr(out, "y", y);
  attr(out, "width", size.x);
  attr(out, "height", size.y);
  out += " rx=\"4\" fill=\"#ffffff\" fill-opacity=\"0.92\" stroke=\"#c8c8c8\"/>\n";
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& it = items[i];
    const double cy = y + legend_pad + legend_row * (static_cast<double>(i) + 0.5) - 2;
    const double x0 = x + legend_pad, x1 = x0 + legend_sample;
    if (it.st.line) {
      out += "<line stroke=\"" + it.st.colour + "\" stroke-width=\"" + num(it.st.width) + '"';
      if (!it.st.dash.empty()) out += " stroke-dasharray=\"" + it.st.dash + '"';
      attr(out, "x1", x0);
      attr(out, "y1", cy);
      attr(out, "x2", x1);
      attr(out, "y2", cy);
      out += "/>\n";
    }
    if (it.st.marker != 0) {
      out += it.st.marker == 1
                 ? "<circle fill=\"" + it.st.colour + "\" stroke=\"#ffffff\" stroke-width=\"0.8\""
                 : "<circle fill=\"#ffffff\" stroke=\"" + it.st.colour + "\" stroke-width=\"1.5\"";
      attr(out, "cx", (x0 + x1) / 2);
      attr(out, "cy", cy);
      out += " r=\"4\"/>\n";
    }
    text(out, x1 + 8, cy + 4.3, escape(it.label), legend_font, "start", ink);
  }
  out += "</g>\n";
}

/// The legend as one row of entries centred on `cx`, text baseline near `y`, no box.
inline void draw_legend_row(std::string& out, const std::vector<legend_item>& items, double cx,
                            double y) {
  const double gap = 26;
  double total = -gap;
  for (const auto& it : items) total += legend_sample + 8 + text_width(it.label, legend_font) + gap;
  double x = cx - total / 2;
  out += "<g class=\"legend\">\n";
  for (const auto& it : items) {
    const double x1 = x + legend_sample;
    if (it.st.line) {
      out += "<line stroke=\"" + it.st.colour + "\" stroke-width=\"" + num(it.st.width) + '"';
      if (!it.st.dash.empty()) out += " stroke-dasharray=\"" + it.st.dash + '"';
      attr(out, "x1", x);
      attr(out, "y1", y - 4);
      attr(out, "x2", x1);
      attr(out, "y2", y - 4);
      out += "/>\n";
    }
    if (it.st.marker != 0) {
      out += it.st.marker == 1
                 ? "<circle fill=\"" + it.st.colour + "\" stroke=\"#ffffff\" stroke-width=\"0.8\""
                 : "<circle fill=\"#ffffff\" stroke=\"" + it.st.colour + "\" stroke-width=\"1.5\"";
      attr(out, "cx", (x + x1) / 2);
      attr(out, "cy", y - 4);
      out += " r=\"4\"/>\n";
    }
    text(out, x1 + 8, y, escape(it.label), legend_font, "start", ink);
    x = x1 + 8 + text_width(it.label, legend_font) + gap;
  }
  out += "</g>\n";
}

/// Whether the segment a-b meets the rectangle [x0, x1] x [y0, y1] (Liang-Barsky).
inline bool segment_hits_box(pt a, pt b, double x0, double y0, double x1, double y1) {
  double t0 = 0, t1 = 1;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
    } else {
      const double t = q[i] / p[i];
      if (p[i] < 0)
        t0 = std::max(t0, t);
      else
        t1 = std::min(t1, t);
      if (t0 > t1) return false;
    }
  }
  return true;
}

/// The top-left corner for a legend of `size` inside the plot area where its box hides the
/// fewest curve segments: positions on a 9 x 9 grid spanning the area are tried, and among
/// equally good ones the one nearest a corner wins (top right, top left, bottom right, bottom
/// left on exact ties).
inline pt legend_corner(const frame& f, pt size, const std::vector<polyline_px>& curves) {
  const double m = 10;
  const double x0 = f.left + m, x1 = std::max(x0, f.right() - m - size.x);
  const double y0 = f.top + m, y1 = std::max(y0, f.bottom() - m - size.y);
  std::vector<polyline_px> thin;
  thin.reserve(curves.size());
  for (const auto& c : curves) thin.push_back(decimate(c));
  const std::array<pt, 4> corners = {pt{x1, y0}, pt{x0, y0}, pt{x1, y1}, pt{x0, y1}};
  pt best{x1, y0};
  double best_cost = std::numeric_limits<double>::infinity();
  constexpr int n = 8;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const pt o{x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * j / n};
      std::size_t hits = 0;
      for (const auto& curve : thin)
        for (std::size_t q = 0; q < curve.size(); ++q) {
          const pt a = curve[q];
          if (std::isnan(a.x)) continue;
          const pt b = q + 1 < curve.size() && !std::isnan(curve[q + 1].x) ? curve[q + 1] : a;
          hits += segment_hits_box(a, b, o.x - 4, o.y - 4, o.x + size.x + 4, o.y + size.y + 4);
        }
      double to_corner = std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < corners.size(); ++c)
        to_corner = std::min(to_corner, std::hypot(o.x - corners[c].x, o.y - corners[c].y) +
                                            0.01 * static_cast<double>(c));
      // One hidden segment outweighs any distance within the plot.
      const double cost = static_cast<double>(hits) * 1e6 + to_corner;
      if (cost < best_cost) best_cost = cost, best = o;
    }
  return best;
}

inline void no_data(std::string& out, const frame& f, std::string_view what = "no data") {
  text(out, f.left + f.width / 2, f.top + f.height / 2, escape(what), 14, "middle", ink_light,
       "font-style=\"italic\"");
}

/// Energy with an SI prefix picked for `reference`: "1.23 mJ/m".
inline std::string energy_label(double e, double reference) {
  static constexpr std::array<std::pair<double, const char*>, 5> units = {
      {{1.0, "J/m"}, {1e-3, "mJ/m"}, {1e-6, "\xC2\xB5J/m"}, {1e-9, "nJ/m"}, {1e-12, "pJ/m"}}};
  for (const auto& [f, u] : units)
    if (reference >= f || f == 1e-12) return significant(e / f, 3) + ' ' + u;
  return significant(e, 3) + " J/m";
}

}  // namespace detail::svg

/// @brief The complete stress-strain curve, drawn like Fig 9: one strain axis in %, the radial
/// strain to the left of zero (negative, dashed) and the axial strain to the right (positive,
/// solid), the axial stress in MPa upwards, the peak marked on both curves and its value (the
/// UCS) in the legend. An empty curve gives the empty axes.
inline std::string stress_strain_svg(const std::vector<measure::curve_point>& curve,
                                     const std::string& title) {
  using namespace detail::svg;
  const double W = 760, H = 540;
  std::string out;
  out.reserve(4096 + curve.size() * 40);
  open_document(out, W, H, title);

  std::vector<double> ea, er, s;
  ea.reserve(curve.size());
  er.reserve(curve.size());
  s.reserve(curve.size());
  extent ex, ey;
  ex.add(0);
  ey.add(0);
  for (const auto& p : curve) {
    ea.push_back(percent * p.axial_strain);
    er.push_back(percent * p.radial_strain);
    s.push_back(p.axial_stress / pa_per_mpa);
    ex.add(ea.back());
    ex.add(er.back());
    ey.add(s.back());
  }
  // Room around the curves, but an axis that starts at zero keeps starting at zero.
  const double padx = 0.04 * (ex.hi - ex.lo);
  // The legend is a row between the title and the plot: inside, it would hide a curve or the
  // zero line wherever it went.
  frame f{82,
          76,
          W - 82 - 30,
          H - 76 - 62,
          linear_scale(ex.lo < 0 ? ex.lo - padx : ex.lo, ex.hi > 0 ? ex.hi + padx : ex.hi, 8, 1),
          linear_scale(ey.lo < 0 ? ey.lo * 1.06 : 0, ey.hi * 1.06 + (ey.hi > 0 ? 0 : 1), 6, 1)};
  draw_axes(out, f, "Strain (%)", "Axial stress (MPa)", "plot-area");

  // The zero of strain divides radial (left) from axial (right), as in Fig 9.
  if (f.x.lo < 0 && f.x.hi > 0) {
    const double x0 = f.px(0);
    out += "<g stroke=\"#8a8a8a\" stroke-width=\"1\">\n";
    line(out, x0, f.top, x0, f.bottom());
    out += "</g>\n";
    text(out, x0 - 8, f.top + 18, "\xE2\x86\x90 radial strain", 12, "end", ink_light,
         "font-style=\"italic\"");
    text(out, x0 + 8, f.top + 18, "axial strain \xE2\x86\x92", 12, "start", ink_light,
         "font-style=\"italic\"");
  }

  if (curve.empty()) {
    no_data(out, f);
    close_document(out);
    return out;
  }

  const polyline_px pa = to_pixels(f, ea, s), pr = to_pixels(f, er, s);
  const style sa{axial_colour, 2.2, "", 0, true};
  const style sr{radial_colour, 2.2, "7 4", 0, true};
  draw_series(out, pr, sr, "plot-area");
  draw_series(out, pa, sa, "plot-area");

  // The peak: a faint level line at the UCS and a dot on each curve.
  const std::size_t ip = measure::peak_index(curve);
  const double ucs = s[ip];
  if (std::isfinite(ucs)) {
    out += "<g stroke=\"#9a9a9a\" stroke-width=\"1\" stroke-dasharray=\"2 3\">\n";
    line(out, f.left, f.py(ucs), f.right(), f.py(ucs));
    out += "</g>\n<g class=\"peak\" fill=\"#111111\" stroke=\"#ffffff\" stroke-width=\"1.2\">\n";
    if (std::isfinite(ea[ip])) circle(out, f.px(ea[ip]), f.py(ucs), 4.5);
    if (std::isfinite(er[ip])) circle(out, f.px(er[ip]), f.py(ucs), 4.5);
    out += "</g>\n";
  }

  std::vector<legend_item> items = {{"Axial strain", sa}, {"Radial strain", sr}};
  if (std::isfinite(ucs))
    items.push_back({"Peak: UCS = " + fixed(ucs, 2) + " MPa", style{"#111111", 0, "", 1, false}});
  draw_legend_row(out, items, W / 2, 57);
  close_document(out);
  return out;
}

/// @brief Crack maps drawn like Fig 10: two panels side by side, the cracks up to and including
/// step `split_step` ("pre-peak", give the step of the peak) and those after it ("post-peak"),
/// each in the specimen outline [0, width] x [0, height] (m) drawn to scale. Tensile cracks are
/// filled circles, shear cracks open circles, and a circle's area is proportional to its eq 15
/// energy (diameter ~ sqrt(energy / largest energy of both panels), one scale for both; a
/// zero-energy crack still shows as a dot). With `x` and `r` the particles are drawn faintly
/// behind the cracks (once, reused in both panels).
inline std::string crack_map_svg(const std::vector<bond::crack>& cracks, double width,
                                 double height, std::uint64_t split_step, const std::string& title,
                                 const std::vector<vec2>* x, const std::vector<double>* r) {
  using namespace detail::svg;
  require_positive("crack_map_svg width", width);
  require_positive("crack_map_svg height", height);
  if ((x == nullptr) != (r == nullptr))
    throw parameter_error("crack_map_svg: give both particle positions and radii, or neither");
  if (x != nullptr && x->size() != r->size())
    throw parameter_error("crack_map_svg: " + std::to_string(x->size()) + " positions but " +
                          std::to_string(r->size()) + " radii");

  // Both panels share one scale (px per m): as tall as 560 px or as wide as 330 px.
  const double k = std::min(560.0 / height, 330.0 / width);
  const double pw = width * k, ph = height * k;
  const double gap = 64, margin = 44;
  const double legend_h = 104;
  const double W = std::max(2 * pw + gap + 2 * margin, 600.0);
  const double top = 100;  // below the title and the panel headings
  const double H = top + ph + 24 + legend_h;
  const double left0 = (W - (2 * pw + gap)) / 2;
  const std::array<double, 2> left = {left0, left0 + pw + gap};

  double e_max = 0;
  std::array<std::array<std::size_t, 2>, 2> count{};  // [panel][tensile, shear]
  for (const auto& c : cracks) {
    if (std::isfinite(c.energy)) e_max = std::max(e_max, c.energy);
    ++count[c.step <= split_step ? 0 : 1][c.mode == bond::crack_mode::tensile ? 0 : 1];
  }
  // The largest crack gets a circle of 4.5% of the shorter side (a few grain diameters for the
  // paper's 9457-particle specimen); the smallest visible dot is 0.6 px across.
  const double d_max = std::clamp(0.045 * std::min(pw, ph), 6.0, 22.0);
  const auto radius = [&](double e) {
    const double d = e_max > 0 && e > 0 ? d_max * std::sqrt(std::min(e, e_max) / e_max) : 0;
    return std::max(0.5 * d, 0.6);
  };

  std::string out;
  out.reserve(8192 + cracks.size() * 48 + (x != nullptr ? x->size() * 44 : 0));
  open_document(out, W, H, title);

  if (x != nullptr) {
    out +=
        "<defs><g id=\"particles\" class=\"particles\" fill=\"#e4e4e4\" stroke=\"#d2d2d2\" "
        "stroke-width=\"0.35\">\n";
    for (std::size_t i = 0; i < x->size(); ++i)
      circle(out, (*x)[i].x() * k, (height - (*x)[i].y()) * k, (*r)[i] * k);
    out += "</g></defs>\n";
  }

  // Each crack list sorted by energy, largest first, so that small circles stay visible on
  // top of large ones; shear (open) drawn over tensile (filled).
  std::array<std::array<std::vector<const bond::crack*>, 2>, 2> groups;
  for (const auto& c : cracks)
    groups[c.step <= split_step ? 0 : 1][c.mode == bond::crack_mode::tensile ? 0 : 1].push_back(&c);
  for (auto& panel : groups)
    for (auto& g : panel)
      std::stable_sort(g.begin(), g.end(), [](const bond::crack* a, const bond::crack* b) {
        return a->energy > b->energy;
      });

  const std::array<std::string, 2> heading = {
      "Pre-peak (step \xE2\x89\xA4 " + std::to_string(split_step) + ")", "Post-peak"};
  for (int p = 0; p < 2; ++p) {
    const double cx = left[p] + pw / 2;
    text(out, cx, 62, escape(heading[p]), 14, "middle", ink, "font-weight=\"bold\"");
    text(out, cx, 81,
         std::to_string(count[p][0]) + " tensile, " + std::to_string(count[p][1]) + " shear", 12,
         "middle", ink_light);
    out += "<g class=\"panel\" transform=\"translate(" + num(left[p]) + ' ' + num(top) + ")\">\n";
    out += "<rect x=\"0\" y=\"0\"";
    attr(out, "width", pw);
    attr(out, "height", ph);
    out += " fill=\"#fbfbfb\" stroke=\"none\"/>\n";
    if (x != nullptr) out += "<use href=\"#particles\" xlink:href=\"#particles\"/>\n";
    for (int m = 0; m < 2; ++m) {
      const auto& g = groups[p][m];
      if (g.empty()) continue;
      out += m == 0 ? "<g class=\"cracks tensile\" fill=\"" + std::string(tensile_colour) +
                          "\" fill-opacity=\"0.85\" stroke=\"#7b1f16\" stroke-width=\"0.4\">\n"
                    : "<g class=\"cracks shear\" fill=\"none\" stroke=\"" +
                          std::string(shear_colour) + "\" stroke-width=\"1.1\">\n";
      for (const bond::crack* c : g)
        circle(out, c->position.x() * k, (height - c->position.y()) * k, radius(c->energy));
      out += "</g>\n";
    }
    if (count[p][0] + count[p][1] == 0)
      text(out, pw / 2, ph / 2, "no cracks", 13, "middle", ink_light, "font-style=\"italic\"");
    out += "<rect x=\"0\" y=\"0\"";
    attr(out, "width", pw);
    attr(out, "height", ph);
    out += " fill=\"none\" stroke=\"#333333\" stroke-width=\"1.2\"/>\n</g>\n";
  }

  // Legend: the two kinds, the energy scale, and a scale bar.
  const double ly = top + ph + 34;
  double lx = left0;
  out += "<g class=\"legend\">\n";
  out += "<circle fill=\"" + std::string(tensile_colour) +
         "\" fill-opacity=\"0.85\" stroke=\"#7b1f16\" stroke-width=\"0.4\"";
  attr(out, "cx", lx + 6);
  attr(out, "cy", ly);
  out += " r=\"5\"/>\n";
  text(out, lx + 18, ly + 4.3, "tensile crack", 12.5);
  lx += 18 + text_width("tensile crack", 12.5) + 24;
  out += "<circle fill=\"none\" stroke=\"" + std::string(shear_colour) + "\" stroke-width=\"1.1\"";
  attr(out, "cx", lx + 6);
  attr(out, "cy", ly);
  out += " r=\"5\"/>\n";
  text(out, lx + 18, ly + 4.3, "shear crack", 12.5);

  // A scale bar of a round length near a quarter of the specimen width.
  {
    const double mm = nice_step(width * 1e3, 4);  // mm
    const double len = mm * 1e-3 * k;
    const double bx = left0 + 2 * pw + gap - len;
    out += "<g stroke=\"#333333\" stroke-width=\"1.5\">\n";
    line(out, bx, ly + 2, bx + len, ly + 2);
    line(out, bx, ly - 2, bx, ly + 6);
    line(out, bx + len, ly - 2, bx + len, ly + 6);
    out += "</g>\n";
    text(out, bx + len / 2, ly - 6, escape(fixed(mm, decimals_of(mm)) + " mm"), 12, "middle");
  }

  // Energy key: circles of the largest energy, a quarter and a sixteenth of it.
  const double ey = ly + 22 + d_max / 2;
  if (e_max > 0) {
    lx = left0;
    text(out, lx, ey + 4.3, "AE energy (eq 15):", 12.5);
    lx += text_width("AE energy (eq 15):", 12.5) + 10;
    for (const double frac : {1.0, 0.25, 1.0 / 16}) {
      const double rr = radius(frac * e_max);
      out += "<circle fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"";
      attr(out, "cx", lx + rr);
      attr(out, "cy", ey);
      attr(out, "r", rr);
      out += "/>\n";
      const std::string label = energy_label(frac * e_max, e_max);
      text(out, lx + 2 * rr + 5, ey + 4.3, escape(label), 12, "start", ink_light);
      lx += 2 * rr + 5 + text_width(label, 12) + 16;
    }
  }
  text(out, left0, ey + d_max / 2 + 24,
       "Circle area proportional to energy; filled: tensile, open: shear.", 11, "start", ink_light,
       "font-style=\"italic\"");
  out += "</g>\n";
  close_document(out);
  return out;
}

/// @brief crack_map_svg without the particles.
inline std::string crack_map_svg(const std::vector<bond::crack>& cracks, double width,
                                 double height, std::uint64_t split_step,
                                 const std::string& title) {
  return crack_map_svg(cracks, width, height, split_step, title, nullptr, nullptr);
}

/// @brief Local stress-strain curves drawn like Fig 14: for each of the nine regions of Fig 13
/// its local axial strain (x, %, positive in shortening) against the axial stress of the whole
/// specimen (y, MPa), each curve labelled with its region number at its largest strain, and a
/// sketch of the 3 x 3 regions (numbered row by row from the top left, as
/// measure::place_local_gauges) as the legend. The specimen's own axial strain is drawn as a
/// grey dashed reference. `local[i]` belongs to `curve[i]`; the sizes must match.
inline std::string local_strain_svg(const std::vector<measure::curve_point>& curve,
                                    const std::vector<std::array<double, 9>>& local,
                                    const std::string& title) {
  using namespace detail::svg;
  if (curve.size() != local.size())
    throw parameter_error("local_strain_svg: " + std::to_string(curve.size()) +
                          " curve points but " + std::to_string(local.size()) +
                          " local strain records");
  const double W = 840, H = 540;
  std::string out;
  out.reserve(8192 + curve.size() * 160);
  open_document(out, W, H, title);

  std::array<std::vector<double>, 9> e;
  std::vector<double> s, eg;
  extent ex, ey;
  ex.add(0);
  ey.add(0);
  for (std::size_t i = 0; i < curve.size(); ++i) {
    s.push_back(curve[i].axial_stress / pa_per_mpa);
    eg.push_back(percent * curve[i].axial_strain);
    ey.add(s.back());
    for (std::size_t k = 0; k < 9; ++k) {
      e[k].push_back(percent * local[i][k]);
      ex.add(e[k].back());
    }
  }
  const double padx = 0.04 * (ex.hi - ex.lo);
  frame f{82,
          58,
          W - 82 - 170,
          H - 58 - 66,
          linear_scale(ex.lo < 0 ? ex.lo - padx : ex.lo, ex.hi + padx, 8, 1),
          linear_scale(ey.lo < 0 ? ey.lo * 1.06 : 0, ey.hi * 1.06 + (ey.hi > 0 ? 0 : 1), 6, 1)};
  draw_axes(out, f, "Local axial strain (%)", "Axial stress (MPa)", "plot-area");
  if (f.x.lo < 0 && f.x.hi > 0) {
    out += "<g stroke=\"#b0b0b0\" stroke-width=\"1\">\n";
    line(out, f.px(0), f.top, f.px(0), f.bottom());
    out += "</g>\n";
  }

  // The sketch of the regions (Fig 13), right of the plot: tinted cells with their numbers.
  const double sw = 66, sh = 66 * 143.0 / 51.0;  // the paper's 51 mm x 143 mm specimen
  const double sx = f.right() + 52, sy = f.top + 26;
  text(out, sx + sw / 2, f.top + 12, "Regions", 12.5, "middle", ink, "font-weight=\"bold\"");
  out += "<g class=\"regions\">\n";
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      const int k = 3 * row + col;
      const double cx = sx + col * sw / 3, cy = sy + row * sh / 3;
      out += "<rect fill=\"" + std::string(palette[static_cast<std::size_t>(k)]) +
             "\" fill-opacity=\"0.16\" stroke=\"#9a9a9a\" stroke-width=\"0.8\"";
      attr(out, "x", cx);
      attr(out, "y", cy);
      attr(out, "width", sw / 3);
      attr(out, "height", sh / 3);
      out += "/>\n";
      text(out, cx + sw / 6, cy + sh / 6 + 5, std::to_string(k + 1), 14, "middle",
           palette[static_cast<std::size_t>(k)], "font-weight=\"bold\"");
    }
  out += "<rect fill=\"none\" stroke=\"#333333\" stroke-width=\"1.2\"";
  attr(out, "x", sx);
  attr(out, "y", sy);
  attr(out, "width", sw);
  attr(out, "height", sh);
  out += "/>\n</g>\n";
  {
    const double y = sy + sh + 28, cx = sx + sw / 2;
    out += "<g stroke=\"#7f7f7f\" stroke-width=\"1.6\" stroke-dasharray=\"6 4\">\n";
    line(out, cx - 18, y, cx + 18, y);
    out += "</g>\n";
    text(out, cx, y + 19, "whole specimen", 12, "middle");
  }

  if (curve.empty()) {
    no_data(out, f);
    close_document(out);
    return out;
  }

  draw_series(out, to_pixels(f, eg, s), style{"#7f7f7f", 1.6, "6 4", 0, true}, "plot-area");
  std::array<polyline_px, 9> px;
  for (std::size_t k = 0; k < 9; ++k) {
    px[k] = to_pixels(f, e[k], s);
    draw_series(out, px[k], style{palette[k], 1.8, "", 0, true}, "plot-area");
  }

  // Region numbers at the tip (largest strain) of each curve, moved up or down in steps of a
  // line until they overlap no number already placed, with a leader line when moved.
  struct box {
    double x0, y0, x1, y1;
  };
  std::vector<box> placed;
  std::array<std::size_t, 9> order{};
  std::array<pt, 9> tip{};
  for (std::size_t k = 0; k < 9; ++k) {
    order[k] = k;
    std::size_t best = 0;
    for (std::size_t i = 0; i < e[k].size(); ++i)
      if (std::isfinite(e[k][i]) && std::isfinite(s[i]) &&
          (!std::isfinite(e[k][best]) || e[k][i] > e[k][best]))
        best = i;
    tip[k] = px[k].empty() ? pt{nan, nan} : px[k][best];
  }
  // Top to bottom; a curve without a finite point (NaN tip) last.
  const auto key = [&](std::size_t k) {
    return std::isnan(tip[k].y) ? std::numeric_limits<double>::infinity() : tip[k].y;
  };
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  const double lh = 15, lw = 11;  // a one-digit bold label with its halo, px
  out +=
      "<g class=\"region-labels\" font-weight=\"bold\" stroke=\"#ffffff\" stroke-width=\"3\" "
      "paint-order=\"stroke\" stroke-linejoin=\"round\">\n";
  for (const std::size_t k : order) {
    const pt a = tip[k];
    if (std::isnan(a.x)) continue;
    const bool left_side = a.x + 6 + lw > f.right() - 2;
    const double x0 = left_side ? a.x - 6 - lw : a.x + 6;
    double dy = 0;
    for (int attempt = 0; attempt < 17; ++attempt) {
      const int rung = (attempt + 1) / 2;  // 0, 1, 1, 2, 2, ...: alternately below and above
      const double d = (attempt % 2 == 1 ? -1.0 : 1.0) * rung * 0.75 * lh;
      const box b{x0, a.y + d - lh / 2, x0 + lw, a.y + d + lh / 2};
      const bool inside = b.y0 >= f.top && b.y1 <= f.bottom();
      const bool free = std::none_of(placed.begin(), placed.end(), [&](const box& o) {
        return b.x0 < o.x1 + 1 && o.x0 < b.x1 + 1 && b.y0 < o.y1 && o.y0 < b.y1;
      });
      if (inside && free) {
        dy = d;
        break;
      }
    }
    placed.push_back({x0, a.y + dy - lh / 2, x0 + lw, a.y + dy + lh / 2});
    if (std::abs(dy) > 1) {
      out += "<line stroke=\"" + std::string(palette[k]) + "\" stroke-width=\"0.8\"";
      attr(out, "x1", a.x);
      attr(out, "y1", a.y);
      attr(out, "x2", left_side ? x0 + lw : x0);
      attr(out, "y2", a.y + dy);
      out += "/>\n";
    }
    text(out, x0 + lw / 2, a.y + dy + 4.8, std::to_string(k + 1), 13.5, "middle", palette[k]);
  }
  out += "</g>\n";
  close_document(out);
  return out;
}

/// @brief A generic line plot: several named series of (x, y), axis labels, optional log axes
/// (whole decades, minor ticks at 2..9), legend in the emptiest corner. For the docs and the
/// benchmarks, e.g. the error of a run against its wall time.
inline std::string xy_svg(const std::vector<xy_series>& series, const xy_plot& plot) {
  using namespace detail::svg;
  require_positive("xy_svg width", plot.width);
  require_positive("xy_svg height", plot.height);
  const double W = plot.width, H = plot.height;
  std::string out;
  open_document(out, W, H, plot.title);

  extent ex, ey;
  ex.positive = plot.log_x;
  ey.positive = plot.log_y;
  for (const auto& sr : series) {
    const std::size_t n = std::min(sr.x.size(), sr.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      // A point counts only if both of its coordinates can be drawn.
      if (!std::isfinite(sr.x[i]) || !std::isfinite(sr.y[i])) continue;
      if ((plot.log_x && !(sr.x[i] > 0)) || (plot.log_y && !(sr.y[i] > 0))) continue;
      ex.add(sr.x[i]);
      ey.add(sr.y[i]);
    }
  }
  const bool empty = ex.empty();
  if (empty) ex = extent{1, 10}, ey = extent{1, 10};
  const auto make = [](const extent& e, bool log, double pad) {
    if (log) return log_scale(e.lo, e.hi);
    const double d = pad * (e.hi - e.lo);
    return linear_scale(e.lo - d, e.hi + d, 7);
  };
  frame f{84, plot.title.empty() ? 24.0 : 52.0, 0,
          0,  make(ex, plot.log_x, 0.02),       make(ey, plot.log_y, 0.04)};
  f.width = W - f.left - 28;
  f.height = H - f.top - 64;
  draw_axes(out, f, plot.x_label, plot.y_label, "plot-area");
  if (empty) {
    no_data(out, f);
    close_document(out);
    return out;
  }

  std::vector<legend_item> items;
  std::vector<polyline_px> curves;
  std::size_t next_colour = 0;
  for (const auto& sr : series) {
    if (sr.x.size() != sr.y.size())
      throw parameter_error("xy_svg: series '" + sr.name + "' has " + std::to_string(sr.x.size()) +
                            " x values but " + std::to_string(sr.y.size()) + " y values");
    const style st{sr.colour.empty() ? palette[next_colour++ % palette.size()] : sr.colour, 2.0,
                   sr.dashed ? "7 4" : "", sr.markers ? 1 : 0, true};
    curves.push_back(to_pixels(f, sr.x, sr.y));
    draw_series(out, curves.back(), st, "plot-area");
    if (!sr.name.empty()) items.push_back({sr.name, st});
  }
  if (!items.empty()) {
    const pt size = legend_size(items);
    const pt at = legend_corner(f, size, curves);
    draw_legend(out, items, at.x, at.y);
  }
  close_document(out);
  return out;
}

}  // namespace rockdem::io
