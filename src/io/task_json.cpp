#include "auvplan/io/task_json.hpp"

namespace auvplan {

TaskSpec task_from_json(const JsonObject& o) {
  o.allow_only({"id", "priority", "risk", "duration", "name"});
  TaskSpec t;
  if (o.has("id")) t.id = json_id(o.at("id"), o.source(), o.path("id"));
  t.priority = o.number("priority");
  t.risk = o.number("risk");
  t.duration = o.number_or("duration", 0.0);
  (void)o.optional_string("name");  // type-checked only: the docs promise a string
  return t;
}

nlohmann::json task_to_json(const TaskSpec& t) {
  nlohmann::json j = {{"priority", t.priority}, {"risk", t.risk}, {"duration", t.duration}};
  if (!t.id.empty()) j["id"] = t.id;
  return j;
}

}  // namespace auvplan
