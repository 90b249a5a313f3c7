#pragma once
// Charts as PNG through Cairo: line plots (an episode's goal distance over time, phases marked)
// and heat maps (a trial sweep's success rate, tools by containers). The only header with Cairo.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"

namespace tooluse::io {

struct Colour {
  double r = 0, g = 0, b = 0;
};

struct Series {
  std::string label;
  std::vector<double> x, y;
  Colour colour{0.15, 0.35, 0.75};
};

/// A vertical line across the plot with a label at its top (a phase starting).
struct Marker {
  double x = 0;
  std::string label;
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::vector<Marker> markers;
  std::vector<std::pair<double, std::string>> levels;  ///< dashed horizontal lines (a tolerance)
  int width = 900, height = 420;
};

namespace detail {
struct CairoCanvas {
  CairoCanvas(int width, int height)
      : surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), cairo_surface_destroy),
        cr(cairo_create(surface.get()), cairo_destroy) {
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) throw Error("cannot create a " + std::to_string(width) + "x" +
                                                                                 std::to_string(height) + " picture");
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
    cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  void colour(const Colour& c) { cairo_set_source_rgb(cr.get(), c.r, c.g, c.b); }
  void text(double x, double y, const std::string& s, double size, double align = 0.0) {
    cairo_set_font_size(cr.get(), size);
    cairo_text_extents_t e;
    cairo_text_extents(cr.get(), s.c_str(), &e);
    cairo_move_to(cr.get(), x - align * e.x_advance, y);
    cairo_show_text(cr.get(), s.c_str());
  }
  void save(const std::string& path) {
    cairo_surface_flush(surface.get());
    if (cairo_surface_write_to_png(surface.get(), path.c_str()) != CAIRO_STATUS_SUCCESS)
      throw Error("cannot write picture '" + path + "'");
  }
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface;
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr;
};

inline std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

/// A "nice" tick step for a range: 1, 2 or 5 times a power of ten, about `count` ticks.
inline double tick_step(double range, int count) {
  const double raw = range / std::max(count, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}
}  // namespace detail

/// Writes the plot; refuses empty or non-finite data rather than drawing nothing.
inline void save_png(const LinePlot& plot, const std::string& path) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = 0, y1 = -x0;
  for (const auto& s : plot.series) {
    if (s.x.size() != s.y.size()) throw Error("plot '" + plot.title + "': series '" + s.label + "' has unequal x and y");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;  // a gap, not a crash
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]), y1 = std::max(y1, s.y[i]), y0 = std::min(y0, s.y[i]);
    }
  }
  if (!(x1 >= x0)) throw Error("plot '" + plot.title + "' has no finite points");
  for (const auto& [level, label] : plot.levels) y1 = std::max(y1, level);
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y1 = y0 + 1;
  y1 *= 1.05;

  detail::CairoCanvas c(plot.width, plot.height);
  cairo_t* cr = c.cr.get();
  const double left = 70, right = plot.width - 20.0, top = 40, bottom = plot.height - 50.0;
  auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
  auto Y = [&](double y) { return bottom - (y - y0) / (y1 - y0) * (bottom - top); };

  c.colour({0, 0, 0});
  c.text(plot.width / 2.0, 22, plot.title, 15, 0.5);
  c.text((left + right) / 2, plot.height - 12.0, plot.x_label, 12, 0.5);
  cairo_save(cr);
  cairo_translate(cr, 16, (top + bottom) / 2);
  cairo_rotate(cr, -std::numbers::pi / 2);
  c.text(0, 0, plot.y_label, 12, 0.5);
  cairo_restore(cr);

  cairo_set_line_width(cr, 1);
  const double xs = detail::tick_step(x1 - x0, 8), ys = detail::tick_step(y1 - y0, 5);
  for (double t = std::ceil(x0 / xs) * xs; t <= x1 + 1e-12; t += xs) {
    c.colour({0.9, 0.9, 0.9});
    cairo_move_to(cr, X(t), top), cairo_line_to(cr, X(t), bottom), cairo_stroke(cr);
    c.colour({0, 0, 0});
    c.text(X(t), bottom + 16, detail::number(t), 11, 0.5);
  }
  for (double t = std::ceil(y0 / ys) * ys; t <= y1 + 1e-12; t += ys) {
    c.colour({0.9, 0.9, 0.9});
    cairo_move_to(cr, left, Y(t)), cairo_line_to(cr, right, Y(t)), cairo_stroke(cr);
    c.colour({0, 0, 0});
    c.text(left - 6, Y(t) + 4, detail::number(t), 11, 1.0);
  }
  c.colour({0, 0, 0});
  cairo_rectangle(cr, left, top, right - left, bottom - top), cairo_stroke(cr);

  const double dash[] = {6.0, 4.0};
  for (const auto& [level, label] : plot.levels) {
    c.colour({0.8, 0.2, 0.2});
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, left, Y(level)), cairo_line_to(cr, right, Y(level)), cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    c.text(right - 4, Y(level) - 4, label, 11, 1.0);
  }
  for (std::size_t k = 0; k < plot.markers.size(); ++k) {
    const auto& m = plot.markers[k];
    c.colour({0.45, 0.45, 0.45});
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, X(m.x), top), cairo_line_to(cr, X(m.x), bottom), cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    c.text(X(m.x) + 4, top + 14 + 13.0 * static_cast<double>(k % 2), m.label, 11);  // alternate rows: labels do not overlap
  }
  cairo_set_line_width(cr, 1.8);
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const auto& s = plot.series[k];
    c.colour(s.colour);
    bool pen = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        pen = false;
        continue;
      }
      pen ? cairo_line_to(cr, X(s.x[i]), Y(s.y[i])) : cairo_move_to(cr, X(s.x[i]), Y(s.y[i]));
      pen = true;
    }
    cairo_stroke(cr);
    if (!s.label.empty()) c.text(left + 10, bottom - 10 - 14.0 * static_cast<double>(k), s.label, 11);
  }
  c.save(path);
}

/// A table of values in [0, 1] (success rates) as coloured cells, red to green, with the value in
/// each cell; NaN cells (not run) are grey.
struct HeatMap {
  std::string title;
  std::vector<std::string> rows, columns;
  std::vector<std::vector<double>> values;     ///< rows × columns
  std::vector<std::vector<std::string>> text;  ///< optional cell text; the value as a percentage otherwise
};

inline void save_png(const HeatMap& map, const std::string& path) {
  if (map.rows.empty() || map.columns.empty()) throw Error("heat map '" + map.title + "' has no rows or columns");
  if (map.values.size() != map.rows.size()) throw Error("heat map '" + map.title + "': values do not match the rows");
  for (const auto& r : map.values)
    if (r.size() != map.columns.size()) throw Error("heat map '" + map.title + "': a row does not match the columns");
  const double cell_w = 92, cell_h = 30, label_w = 150, header_h = 110, title_h = 34;
  const int width = static_cast<int>(label_w + cell_w * static_cast<double>(map.columns.size()) + 20);
  const int height = static_cast<int>(title_h + header_h + cell_h * static_cast<double>(map.rows.size()) + 20);
  detail::CairoCanvas c(width, height);
  cairo_t* cr = c.cr.get();
  c.colour({0, 0, 0});
  c.text(width / 2.0, 24, map.title, 15, 0.5);
  for (std::size_t j = 0; j < map.columns.size(); ++j) {
    cairo_save(cr);
    cairo_translate(cr, label_w + cell_w * (static_cast<double>(j) + 0.5) + 4, title_h + header_h - 6);
    cairo_rotate(cr, -std::numbers::pi / 4);
    c.text(0, 0, map.columns[j], 12);
    cairo_restore(cr);
  }
  for (std::size_t i = 0; i < map.rows.size(); ++i) {
    const double y = title_h + header_h + cell_h * static_cast<double>(i);
    c.colour({0, 0, 0});
    c.text(label_w - 8, y + cell_h / 2 + 4, map.rows[i], 12, 1.0);
    for (std::size_t j = 0; j < map.columns.size(); ++j) {
      const double v = map.values[i][j], x = label_w + cell_w * static_cast<double>(j);
      const double t = std::clamp(v, 0.0, 1.0);
      c.colour(std::isfinite(v) ? Colour{0.85 - 0.55 * t, 0.35 + 0.45 * t, 0.35} : Colour{0.85, 0.85, 0.85});
      cairo_rectangle(cr, x + 1, y + 1, cell_w - 2, cell_h - 2);
      cairo_fill(cr);
      std::string label = std::isfinite(v) ? detail::number(std::round(100 * v)) + " %" : "-";
      if (i < map.text.size() && j < map.text[i].size() && !map.text[i][j].empty()) label = map.text[i][j];
      c.colour({0, 0, 0});
      c.text(x + cell_w / 2, y + cell_h / 2 + 4, label, 12, 0.5);
    }
  }
  c.save(path);
}

}  // namespace tooluse::io
