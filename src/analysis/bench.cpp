// The benchmark runner: discovery, filters, the runs, validation of every route.

#include "auvplan/analysis/bench.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "auvplan/analysis/reference.hpp"
#include "auvplan/analysis/stats.hpp"
#include "auvplan/eval/validator.hpp"
#include "auvplan/load/load.hpp"
#include "auvplan/model/errors.hpp"
#include "auvplan/planners/registry.hpp"

namespace auvplan {
namespace {

namespace fs = std::filesystem;

bool is_instance_file(const fs::path& p) {
  const std::string name = p.filename().string();
  if (name.empty() || name[0] == '.') return false;
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower.rfind("readme", 0) == 0) return false;
  // Route files sit beside their missions (auvplan solve -o x.route.json).
  if (lower.size() > 11 && lower.ends_with(".route.json")) return false;
  const std::string ext = p.extension().string();
  return ext == ".json" || ext == ".oplib" || ext == ".txt";
}

struct Selected {
  std::string relative;
  fs::path path;
  const ReferenceValue* reference = nullptr;
};

const ReferenceValue* lookup(const std::vector<ReferenceTable>& tables, const std::string& relative,
                             const fs::path& path) {
  for (const auto& t : tables) {
    if (const ReferenceValue* r = t.find(relative)) return r;
  }
  // A CSV elsewhere (e.g. the folder is the parent of the CSV's folder): its own base.
  for (const auto& t : tables) {
    if (const ReferenceValue* r = t.find_file(path.string())) return r;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> discover_instances(const std::string& folder) {
  const fs::path root(folder);
  std::error_code ec;
  if (fs::is_regular_file(root, ec)) return {root.filename().generic_string()};
  if (!fs::is_directory(root, ec)) {
    throw IoError(fmt::format("{}: no such folder or instance file", folder));
  }
  std::vector<std::string> out;
  for (auto it = fs::recursive_directory_iterator(root, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file(ec) && is_instance_file(it->path())) {
      out.push_back(fs::relative(it->path(), root).generic_string());
    }
  }
  if (ec) throw IoError(fmt::format("{}: cannot list the folder: {}", folder, ec.message()));
  std::sort(out.begin(), out.end());
  return out;
}

BenchReport run_benchmark(const BenchOptions& o, const BenchProgress& progress) {
  if (o.seeds < 1) throw InputError("", "--seeds", fmt::format("must be >= 1, got {}", o.seeds));
  if (o.threads < 1) {
    throw InputError("", "--threads", fmt::format("must be >= 1, got {}", o.threads));
  }
  std::vector<ReferenceTable> tables;
  for (const auto& csv : o.reference_csvs) tables.push_back(ReferenceTable::load(csv));

  const auto factory = o.planner_factory ? o.planner_factory
                                         : std::function<std::unique_ptr<Planner>()>(
                                               [&o] { return make_planner(o.planner, o.params); });
  // Made once up front so that an unknown planner or parameter fails before any loading.
  const std::string planner_name(factory()->name());

  const std::vector<std::string> found = discover_instances(o.folder);
  const fs::path root(o.folder);
  const bool single_file = fs::is_regular_file(root);
  std::vector<Selected> selected;
  for (const auto& rel : found) {
    if (!o.filter.empty() && rel.find(o.filter) == std::string::npos) continue;
    const fs::path path = single_file ? root : root / rel;
    const ReferenceValue* ref = lookup(tables, rel, path);
    // The CSV's n spares loading instances that are too large anyway.
    if (o.max_n >= 0 && ref != nullptr && ref->n && *ref->n > o.max_n) continue;
    selected.push_back({rel, path, ref});
  }

  BenchReport report;
  report.planner = planner_name;
  report.time_limit = o.time_limit;
  report.seeds = o.seeds;
  report.threads = o.threads;
  std::size_t total = selected.size() * static_cast<std::size_t>(o.seeds);
  std::size_t done = 0;

  for (const Selected& s : selected) {
    const Mission mission = load_problem(s.path.string());
    if (o.max_n >= 0 && mission.size() > static_cast<std::size_t>(o.max_n)) {
      total -= static_cast<std::size_t>(o.seeds);
      continue;
    }
    std::vector<RunRecord> runs;
    for (int k = 0; k < o.seeds; ++k) {
      RunRecord rec;
      rec.instance = s.relative;
      rec.n = mission.size();
      rec.seed = o.first_seed + static_cast<std::uint64_t>(k);
      if (s.reference != nullptr) {
        rec.reference = s.reference->value;
        rec.reference_status = s.reference->status;
      }
      SolveOptions options;
      options.seed = rec.seed;
      options.threads = o.threads;
      options.cost = o.cost;
      auto planner = factory();
      StopCondition stop;
      if (o.time_limit >= 0.0) stop.with_time_limit(o.time_limit);
      if (o.cpu_time) stop.with_cpu_clock();
      if (o.iterations >= 0) stop.with_max_iterations(o.iterations);
      if (o.stop_at_reference && s.reference != nullptr) {
        stop.with_target_weight(s.reference->value - 1e-9 * std::max(1.0, s.reference->value));
      }
      const auto t0 = std::chrono::steady_clock::now();
      const SolveResult result = planner->solve(mission, stop, options);
      rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

      const ValidationReport check = validate(mission, result.route);
      if (result.found_feasible && !check.ok()) {
        throw InternalError(fmt::format(
            "{}: planner {} (seed {}) reported a feasible route the validator rejects: {}",
            s.path.string(), planner_name, rec.seed, check.summary()));
      }
      rec.feasible = check.ok();
      rec.value = rec.feasible ? check.weight : 0.0;
      rec.gap = relative_gap(rec.reference, rec.value);
      rec.status = result.status;
      rec.bound = result.bound;
      rec.iterations = result.iterations;
      runs.push_back(rec);
      ++done;
      if (progress) progress(rec, done, total);
    }
    // Without a reference, an optimality proof by one of the runs is the reference.
    if (s.reference == nullptr) {
      for (const auto& r : runs) {
        if (r.status == SolveStatus::Optimal && r.feasible) {
          for (auto& q : runs) {
            q.reference = r.value;
            q.reference_status = "proven";
            q.gap = relative_gap(q.reference, q.value);
          }
          break;
        }
      }
    }
    report.instances.push_back(summarise_instance(runs));
    report.runs.insert(report.runs.end(), runs.begin(), runs.end());
  }
  report.overall = summarise(report.runs, report.instances);
  return report;
}

}  // namespace auvplan
