#include "auvplan/replan/events.hpp"

#include <fmt/format.h>

#include "auvplan/model/errors.hpp"

namespace auvplan {

namespace {

bool same_edge(const EdgeRef& a, const EdgeRef& b) {
  return (a.from == b.from && a.to == b.to) || (a.from == b.to && a.to == b.from);
}

void check_not_closed(const MissionState& s, const EdgeRef& e, const std::string& source,
                      const char* what) {
  for (const EdgeRef& c : s.closed) {
    if (same_edge(c, e)) {
      throw InputError(
          source, e.path,
          fmt::format("edge \"{}\"-\"{}\" was closed by an earlier event; it cannot be {}", e.from,
                      e.to, what));
    }
  }
}

}  // namespace

void record_edge_closed(MissionState& s, EdgeRef edge, const std::string& source) {
  check_not_closed(s, edge, source, "closed again");
  s.closed.push_back(std::move(edge));
}

void record_edge_slower(MissionState& s, SlowEdge slower, const std::string& source) {
  check_not_closed(s, slower.edge, source, "slowed");
  s.slower.push_back(std::move(slower));
}

void record_task_added(MissionState& s, AddedTask added, const std::string& source) {
  check_not_closed(s, added.edge, source, "given a task");
  s.added.push_back(std::move(added));
}

void apply_event(MissionState& s, const MissionEvent& e, const Mission& mission,
                 const std::string& source) {
  auto set_elapsed = [&]() {
    if (!e.elapsed) return;
    if (*e.elapsed < s.elapsed) {
      throw InputError(source, "$.elapsed",
                       fmt::format("time goes forward: {} s is before the last report ({} s)",
                                   *e.elapsed, s.elapsed));
    }
    s.elapsed = *e.elapsed;
  };
  auto waypoint = [&](const std::string& id, const char* path) {
    if (mission.find(id) < 0) {
      throw InputError(
          source, path,
          fmt::format("unknown waypoint \"{}\" in mission \"{}\"", id, mission.name()));
    }
    return id;
  };
  if (s.visited.empty()) s.visited.push_back(mission.spec().start);
  s.last_visited_path.clear();  // a path names a field of this event only
  set_elapsed();
  switch (e.type) {
    case MissionEvent::Type::Position:
      if (e.at) {
        const std::string at = waypoint(*e.at, "$.at");
        if (s.on_edge && s.on_edge->to != at && s.on_edge->from != at) {
          throw InputError(
              source, "$.at",
              fmt::format("the vehicle is on edge \"{}\"-\"{}\", it cannot be at \"{}\"",
                          s.on_edge->from, s.on_edge->to, at));
        }
        if (at != s.visited.back()) {
          s.visited.push_back(at);
          s.last_visited_path = "$.at";
        }
        s.at = at;
        s.on_edge.reset();
      } else if (e.on_edge) {
        OnEdge oe = *e.on_edge;
        waypoint(oe.from, "$.edge.from");
        waypoint(oe.to, "$.edge.to");
        if (oe.from != s.visited.back()) {
          s.visited.push_back(oe.from);
          s.last_visited_path = "$.edge.from";
        }
        s.at.reset();
        s.on_edge = std::move(oe);
      }
      return;
    case MissionEvent::Type::TaskDone:
    case MissionEvent::Type::TaskCancelled:
      if (e.task)
        (e.type == MissionEvent::Type::TaskDone ? s.done : s.cancelled).push_back(*e.task);
      return;
    case MissionEvent::Type::TaskAdded:
      if (e.added) record_task_added(s, *e.added, source);
      return;
    case MissionEvent::Type::TaskChanged:
      if (e.changed) s.changed.push_back(*e.changed);
      return;
    case MissionEvent::Type::EdgeClosed:
      if (e.edge) record_edge_closed(s, *e.edge, source);
      return;
    case MissionEvent::Type::EdgeSlower:
      if (e.slower) record_edge_slower(s, *e.slower, source);
      return;
    case MissionEvent::Type::Time:
      if (e.time_available) {
        s.time_available = *e.time_available;
        s.time_remaining.reset();
      }
      if (e.time_remaining) {
        // Kept as a total budget so that later position reports count down from it.
        s.time_available =
            budget_from_remaining(s.elapsed, *e.time_remaining, source, "$.time_remaining");
        s.time_remaining.reset();
      }
      return;
    case MissionEvent::Type::Destination:
      if (e.destination) s.destination = waypoint(*e.destination, "$.destination");
      return;
  }
}

}  // namespace auvplan
