#include "auvplan/plot/route_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "auvplan/env/environment.hpp"
#include "auvplan/export/stops.hpp"
#include "auvplan/export/xml.hpp"

namespace auvplan {
namespace {

constexpr double kWidth = 1200.0;
constexpr double kHeight = 780.0;

struct Box {
  double x, y, w, h;  // pixel rectangle of a panel's plotting area
};

// Maps data ranges onto a panel; y grows downwards on screen unless `flip`.
struct Axes {
  Box box;
  double x0, x1, y0, y1;
  bool flip = true;  // data y up (north, value) -> screen up
  double sx(double x) const { return box.x + (x - x0) / (x1 - x0) * box.w; }
  double sy(double y) const {
    const double f = (y - y0) / (y1 - y0);
    return flip ? box.y + box.h - f * box.h : box.y + f * box.h;
  }
};

double nice_step(double range, int target) {
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

// Rounded for a label; never "-0".
double tick_value(double v) {
  const double r = std::round(v * 1000.0) / 1000.0;
  return r == 0.0 ? 0.0 : r;
}

std::string num(double v) { return fmt::format("{:.1f}", v); }

void frame(std::string& out, const Box& b, const std::string& title) {
  out += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#ffffff\" stroke=\"#999999\"/>\n",
      num(b.x), num(b.y), num(b.w), num(b.h));
  out += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"14\" font-weight=\"bold\">{}</text>\n",
                     num(b.x), num(b.y - 8), xml_escape(title));
}

// Tick labels along both axes, scaled by `xscale`/`yscale` for display units.
void ticks(std::string& out, const Axes& a, double xscale, double yscale, const std::string& xunit,
           const std::string& yunit, bool y_ticks = true) {
  const double xs = nice_step((a.x1 - a.x0) * xscale, 6) / xscale;
  for (double x = std::ceil(a.x0 / xs) * xs; x <= a.x1 + 1e-9; x += xs) {
    out += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#eeeeee\"/>"
        "<text x=\"{0}\" y=\"{3}\" font-size=\"10\" text-anchor=\"middle\">{4:g}</text>\n",
        num(a.sx(x)), num(a.box.y), num(a.box.y + a.box.h), num(a.box.y + a.box.h + 13),
        tick_value(x * xscale));
  }
  const double ys = nice_step((a.y1 - a.y0) * yscale, 5) / yscale;
  for (double y = std::ceil(a.y0 / ys) * ys; y_ticks && y <= a.y1 + 1e-9; y += ys) {
    out += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#eeeeee\"/>"
        "<text x=\"{3}\" y=\"{4}\" font-size=\"10\" text-anchor=\"end\">{5:g}</text>\n",
        num(a.box.x), num(a.sy(y)), num(a.box.x + a.box.w), num(a.box.x - 4), num(a.sy(y) + 3),
        tick_value(y * yscale));
  }
  out += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"10\" text-anchor=\"end\">{}</text>\n",
                     num(a.box.x + a.box.w), num(a.box.y + a.box.h + 26), xml_escape(xunit));
  out += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"10\">{}</text>\n", num(a.box.x + 4),
                     num(a.box.y + 12), xml_escape(yunit));
}

// Light grey for no task, through orange to dark red for the heaviest leg.
std::string weight_colour(double w, double wmax) {
  if (w <= 0.0 || wmax <= 0.0) return "#7f7f7f";
  const double f = std::clamp(w / wmax, 0.0, 1.0);
  const int r = static_cast<int>(std::lround(253 - f * (253 - 165)));
  const int g = static_cast<int>(std::lround(174 - f * (174 - 0)));
  const int b = static_cast<int>(std::lround(97 - f * (97 - 38)));
  return fmt::format("#{:02x}{:02x}{:02x}", r, g, b);
}

void top_view(std::string& out, const Mission& mission, const Route& route, const Environment& env,
              const RouteStops& rs, const Box& panel) {
  double xmin = std::numeric_limits<double>::infinity();
  double xmax = -xmin;
  double ymin = xmin;
  double ymax = -xmin;
  auto grow = [&](double x, double y) {
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  };
  for (NodeIndex i = 0; i < static_cast<NodeIndex>(mission.size()); ++i) {
    grow(mission.waypoint(i).x, mission.waypoint(i).y);
  }
  for (const auto& z : env.zones) {
    for (const auto& p : z.polygon) grow(p.x, p.y);
  }
  double span = std::max({xmax - xmin, ymax - ymin, 1.0}) * 1.08;
  const double cx = 0.5 * (xmin + xmax);
  const double cy = 0.5 * (ymin + ymax);
  // Equal scales on both axes: a square data window in a square panel.
  Axes a{panel, cx - span / 2, cx + span / 2, cy - span / 2, cy + span / 2, true};
  frame(out, panel, "Top view (x east, y north)");
  out += "<g id=\"top-view\">\n";
  ticks(out, a, 1e-3, 1e-3, "x [km]", "y [km]");

  out += "<g id=\"no-go-zones\">\n";
  for (const auto& z : env.zones) {
    std::string pts;
    for (const auto& p : z.polygon) pts += fmt::format("{},{} ", num(a.sx(p.x)), num(a.sy(p.y)));
    out += fmt::format(
        "<polygon points=\"{}\" fill=\"#d62728\" fill-opacity=\"0.25\" stroke=\"#d62728\"><title>{}"
        "</title></polygon>\n",
        pts, xml_escape(z.name));
  }
  out += "</g>\n";

  // Dense graphs (thousands of edges) would bury everything else: fade them with count.
  const double edge_opacity = std::clamp(
      400.0 / static_cast<double>(std::max<std::size_t>(1, mission.edges().size())), 0.1, 1.0);
  out += fmt::format("<g id=\"edges\" stroke-opacity=\"{:.2f}\">\n", edge_opacity);
  for (const auto& e : mission.edges()) {
    const auto& p = mission.waypoint(e.a);
    const auto& q = mission.waypoint(e.b);
    out += fmt::format(
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#cccccc\" stroke-width=\"0.5\"/>\n",
        num(a.sx(p.x)), num(a.sy(p.y)), num(a.sx(q.x)), num(a.sy(q.y)));
  }
  out += "</g>\n";

  out += "<g id=\"currents\">\n";
  if (env.current) {
    const int n = 12;
    double depth = 0.0;
    for (const auto& s : rs.stops) depth += s.depth / static_cast<double>(rs.stops.size());
    std::vector<std::tuple<double, double, CurrentVector>> arrows;
    double cmax = 0.0;
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const double x = a.x0 + (c + 0.5) * span / n;
        const double y = a.y0 + (r + 0.5) * span / n;
        if (!env.current->covers({x, y, depth})) continue;
        const CurrentVector v = env.current->at({x, y, depth});
        cmax = std::max(cmax, std::hypot(v.east, v.north));
        arrows.emplace_back(x, y, v);
      }
    }
    const double cell = panel.w / n;
    for (const auto& [x, y, v] : arrows) {
      if (cmax <= 0.0) break;
      const double len = 0.8 * cell * std::hypot(v.east, v.north) / cmax;
      if (len < 1.0) continue;
      const double ang = std::atan2(-v.north, v.east);  // screen y is down
      const double x0 = a.sx(x) - 0.5 * len * std::cos(ang);
      const double y0 = a.sy(y) - 0.5 * len * std::sin(ang);
      const double x1 = a.sx(x) + 0.5 * len * std::cos(ang);
      const double y1 = a.sy(y) + 0.5 * len * std::sin(ang);
      out += fmt::format(
          "<line class=\"current\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#1f77b4\" "
          "stroke-width=\"1.2\" marker-end=\"url(#arrow)\"/>\n",
          num(x0), num(y0), num(x1), num(y1));
    }
    out += fmt::format(
        "<text x=\"{}\" y=\"{}\" font-size=\"10\" fill=\"#1f77b4\" text-anchor=\"end\">current "
        "at {:.0f} m, longest arrow {:.2f} m/s</text>\n",
        num(panel.x + panel.w - 4), num(panel.y + 12), depth, cmax);
  }
  out += "</g>\n";

  double wmax = 0.0;
  for (const auto& e : mission.edges()) wmax = std::max(wmax, e.weight);
  out += "<g id=\"route\">\n";
  for (std::size_t k = 1; k < rs.stops.size(); ++k) {
    const auto& p = rs.stops[k - 1];
    const auto& q = rs.stops[k];
    const bool task = q.leg_weight > 0.0;
    out += fmt::format(
        "<line class=\"leg\" data-weight=\"{}\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" "
        "stroke=\"{}\" stroke-width=\"{}\"{}><title>{} -&gt; {}: weight {:.3g}</title></line>\n",
        q.leg_weight, num(a.sx(p.x)), num(a.sy(p.y)), num(a.sx(q.x)), num(a.sy(q.y)),
        weight_colour(q.leg_weight, wmax), task ? 3.0 : 1.5,
        task ? "" : " stroke-dasharray=\"5,3\"", xml_escape(p.id), xml_escape(q.id), q.leg_weight);
  }
  out += "</g>\n";

  out += "<g id=\"waypoints\">\n";
  std::vector<char> visited(mission.size(), 0);
  for (const NodeIndex i : route.nodes) visited[static_cast<std::size_t>(i)] = 1;
  for (NodeIndex i = 0; i < static_cast<NodeIndex>(mission.size()); ++i) {
    const auto& w = mission.waypoint(i);
    const bool terminal = i == mission.start() || i == mission.destination();
    const char* fill = terminal                               ? "#2ca02c"
                       : visited[static_cast<std::size_t>(i)] ? "#333333"
                                                              : "#ffffff";
    out += fmt::format(
        "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\" stroke=\"#333333\"><title>{} ({:.0f}, "
        "{:.0f}, {:.0f} m)</title></circle>\n",
        num(a.sx(w.x)), num(a.sy(w.y)), terminal ? 6 : 3, fill, xml_escape(w.id), w.x, w.y, w.z);
  }
  out += "</g>\n</g>\n";
  // Legend for the shading.
  const double lx = panel.x;
  const double ly = panel.y + panel.h + 36;
  out += fmt::format(
      "<g id=\"legend\"><text x=\"{}\" y=\"{}\" font-size=\"11\">legs: dashed = transit only; "
      "colour = task weight (light = {:.2g}, dark = {:.2g}); green = start/destination</text>",
      num(lx), num(ly), 0.0, wmax);
  for (int k = 0; k <= 10; ++k) {
    out +=
        fmt::format("<rect x=\"{}\" y=\"{}\" width=\"14\" height=\"8\" fill=\"{}\"/>",
                    num(lx + 14 * k), num(ly + 6), weight_colour(wmax * (k + 0.01) / 10.0, wmax));
  }
  out += "</g>\n";
}

void depth_profile(std::string& out, const RouteStops& rs, const Environment& env, const Box& b) {
  std::vector<double> s(rs.stops.size(), 0.0);
  for (std::size_t k = 1; k < rs.stops.size(); ++k) {
    const auto& p = rs.stops[k - 1];
    const auto& q = rs.stops[k];
    s[k] = s[k - 1] + std::hypot(q.x - p.x, q.y - p.y);
  }
  double zmax = 1.0;
  for (const auto& st : rs.stops) zmax = std::max(zmax, st.depth);
  // The seafloor along the route when a bathymetry grid is given.
  std::vector<std::pair<double, double>> floor;
  if (env.bathymetry && env.frame) {
    for (std::size_t k = 1; k < rs.stops.size(); ++k) {
      const auto& p = rs.stops[k - 1];
      const auto& q = rs.stops[k];
      const int n = std::max(1, static_cast<int>((s[k] - s[k - 1]) / 200.0));
      for (int j = 0; j <= n; ++j) {
        const double f = static_cast<double>(j) / n;
        const GeoPoint g = env.frame->to_geo({p.x + f * (q.x - p.x), p.y + f * (q.y - p.y), 0.0});
        const double elev = env.bathymetry->grid.sample(g.lat, g.lon, 0.0);
        if (!std::isnan(elev)) {
          floor.emplace_back(s[k - 1] + f * (s[k] - s[k - 1]), -elev);
          zmax = std::max(zmax, -elev);
        }
      }
    }
  }
  const double smax = std::max(1.0, s.empty() ? 1.0 : s.back());
  Axes a{b, 0.0, smax, 0.0, zmax * 1.1, false};
  frame(out, b, "Depth profile along the route");
  ticks(out, a, 1e-3, 1.0, "distance along route [km]", "depth [m]");
  std::string pts;
  for (std::size_t k = 0; k < rs.stops.size(); ++k) {
    pts += fmt::format("{},{} ", num(a.sx(s[k])), num(a.sy(rs.stops[k].depth)));
  }
  out += "<g id=\"depth-profile\">\n";
  if (!floor.empty()) {
    std::string fp;
    for (const auto& [d, z] : floor) fp += fmt::format("{},{} ", num(a.sx(d)), num(a.sy(z)));
    out += fmt::format(
        "<polyline id=\"seafloor\" points=\"{}\" fill=\"none\" stroke=\"#8c564b\" "
        "stroke-width=\"1.5\"/>\n",
        fp);
  }
  out += fmt::format(
      "<polyline points=\"{}\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\"/>\n", pts);
  for (std::size_t k = 0; k < rs.stops.size(); ++k) {
    out += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"2.5\" fill=\"#1f77b4\"/>\n",
                       num(a.sx(s[k])), num(a.sy(rs.stops[k].depth)));
  }
  out += "</g>\n";
}

void timeline(std::string& out, const RouteStops& rs, const Box& b) {
  const double end = rs.stops.empty() ? 0.0 : rs.stops.back().arrival + rs.stops.back().hold;
  const double tmax = std::max({rs.time_available, end, 1.0}) * 1.05;
  Axes a{b, 0.0, tmax, 0.0, 1.0, false};
  frame(out, b, fmt::format("Timeline: {:.0f} s of {:.0f} s available", end, rs.time_available));
  ticks(out, a, 1.0 / 3600.0, 1.0, "time [h]", "", false);
  out += "<g id=\"timeline\">\n";
  double depart = 0.0;
  const double y = b.y + 0.3 * b.h;
  const double h = 0.4 * b.h;
  for (std::size_t k = 0; k < rs.stops.size(); ++k) {
    const auto& st = rs.stops[k];
    if (k > 0) {
      const bool task = st.leg_weight > 0.0;
      out += fmt::format(
          "<rect class=\"{}\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" "
          "stroke=\"#ffffff\" stroke-width=\"0.5\"><title>{} -&gt; {}{}</title></rect>\n",
          task ? "task" : "transit", num(a.sx(depart)), num(y),
          num(std::max(0.5, a.sx(st.arrival) - a.sx(depart))), num(h), task ? "#ff7f0e" : "#bbbbbb",
          xml_escape(rs.stops[k - 1].id), xml_escape(st.id),
          st.task.empty() ? "" : xml_escape(": " + st.task));
    }
    if (st.hold > 0.0) {
      out += fmt::format(
          "<rect class=\"hold\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#9467bd\"/>\n",
          num(a.sx(st.arrival)), num(y),
          num(std::max(0.5, a.sx(st.arrival + st.hold) - a.sx(st.arrival))), num(h));
    }
    depart = st.arrival + st.hold;
  }
  out += fmt::format(
      "<line id=\"time-available\" x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#d62728\" "
      "stroke-width=\"2\"/><text x=\"{3}\" y=\"{4}\" font-size=\"10\" fill=\"#d62728\" "
      "text-anchor=\"end\">time available</text>\n",
      num(a.sx(rs.time_available)), num(b.y), num(b.y + b.h), num(a.sx(rs.time_available) - 3),
      num(b.y + 12));
  out += fmt::format(
      "<text x=\"{}\" y=\"{}\" font-size=\"10\">orange = leg with task, grey = transit, purple = "
      "waypoint task</text>\n",
      num(b.x + 4), num(b.y + b.h - 6));
  out += "</g>\n";
}

void convergence(std::string& out, const std::vector<double>& curve, const Box& b) {
  frame(out, b, "Convergence (best cost or -weight per iteration)");
  out += "<g id=\"convergence\">\n";
  std::vector<double> finite;
  for (const double v : curve) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.size() < 2) {
    out += fmt::format(
        "<text x=\"{}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\" fill=\"#777777\">no "
        "convergence data in the route file</text>\n</g>\n",
        num(b.x + b.w / 2), num(b.y + b.h / 2));
    return;
  }
  auto [lo, hi] = std::minmax_element(finite.begin(), finite.end());
  double y0 = *lo;
  double y1 = *hi;
  if (y1 - y0 < 1e-12) {
    y0 -= 0.5;
    y1 += 0.5;
  }
  const double pad = 0.05 * (y1 - y0);
  Axes a{b, 0.0, static_cast<double>(finite.size() - 1), y0 - pad, y1 + pad, true};
  ticks(out, a, 1.0, 1.0, "iteration", "");
  std::string pts;
  // At most ~2 points per pixel: long runs are thinned.
  const std::size_t stride =
      std::max<std::size_t>(1, finite.size() / static_cast<std::size_t>(2 * b.w));
  for (std::size_t k = 0; k < finite.size(); k += stride) {
    pts += fmt::format("{},{} ", num(a.sx(static_cast<double>(k))), num(a.sy(finite[k])));
  }
  pts += fmt::format("{},{}", num(a.sx(static_cast<double>(finite.size() - 1))),
                     num(a.sy(finite.back())));
  out += fmt::format(
      "<polyline points=\"{}\" fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"1.5\"/>\n</g>\n",
      pts);
}

}  // namespace

std::string plot_route_svg(const Mission& mission, const Route& route, const PlotOptions& options) {
  const Environment env = build_environment(mission.spec());
  const RouteStops rs = route_stops(mission, route);
  std::string out = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\" font-family=\"sans-serif\">\n",
      kWidth, kHeight);
  out +=
      "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"5\" "
      "markerHeight=\"5\" orient=\"auto\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#1f77b4\"/>"
      "</marker></defs>\n";
  out += fmt::format("<rect width=\"{}\" height=\"{}\" fill=\"#fafafa\"/>\n", kWidth, kHeight);
  double weight = 0.0;
  for (const auto& s : rs.stops) weight += s.leg_weight;
  const double end = rs.stops.empty() ? 0.0 : rs.stops.back().arrival + rs.stops.back().hold;
  out += fmt::format(
      "<text id=\"title\" x=\"20\" y=\"24\" font-size=\"18\" font-weight=\"bold\">{}</text>\n"
      "<text x=\"20\" y=\"42\" font-size=\"12\">{} waypoints, {} edges; route of {} legs, edge "
      "weight {:.3f}, {:.0f} s of {:.0f} s{}</text>\n",
      xml_escape(options.title.empty() ? mission.name() : options.title), mission.size(),
      mission.edges().size(), route.legs(), weight, end, mission.time_available(),
      env.current ? xml_escape("; current: " + env.current_description) : "");
  top_view(out, mission, route, env, rs, {50, 80, 600, 600});
  depth_profile(out, rs, env, {740, 80, 430, 170});
  timeline(out, rs, {740, 320, 430, 150});
  convergence(out, options.convergence, {740, 540, 430, 170});
  out += "</svg>\n";
  return out;
}

}  // namespace auvplan
