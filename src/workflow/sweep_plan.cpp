#include "workflow/sweep_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/memory_estimate.h"
#include "workflow/model_system.h"
#include "workflow/prepare_job.h"

namespace granpack {

namespace {

std::vector<std::string> split_list(const std::string& key, const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) throw InputError(fmt::format("{} '{}': an empty item in the comma-separated list", key, text));
    items.push_back(item);
  }
  if (items.empty() || text.back() == ',')
    throw InputError(fmt::format("{} '{}': need a non-empty comma-separated list", key, text));
  std::set<std::string> seen;
  for (const auto& item : items)
    if (!seen.insert(item).second) throw InputError(fmt::format("{} '{}': '{}' appears twice", key, text, item));
  return items;
}

double parse_number(const std::string& key, const std::string& item) {
  char* end = nullptr;
  const double v = std::strtod(item.c_str(), &end);
  if (end == item.c_str() || *end != '\0' || !std::isfinite(v))
    throw InputError(fmt::format("{}: '{}' is not a number", key, item));
  return v;
}

std::vector<double> pressure_list(const std::string& key, const std::string& text) {
  std::vector<double> out;
  for (const auto& item : split_list(key, text)) {
    const double p = parse_number(key, item);
    if (!(p > 0.0)) throw InputError(fmt::format("{}: {}: every target pressure must be > 0 [Pa] (2D: [N/m])", key, item));
    out.push_back(p);
  }
  return out;
}

}  // namespace

std::string pressure_label(double p) {
  std::string mantissa = fmt::format("{:.5e}", p);  // "2.50000e+05": six digits, as the names' uniqueness check says
  const std::size_t e = mantissa.find('e');
  std::string exponent = mantissa.substr(e + 1);
  mantissa.erase(e);
  if (mantissa.find('.') != std::string::npos) {
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.') mantissa.pop_back();
  }
  if (exponent.front() == '+') exponent.erase(0, 1);
  return mantissa + "e" + exponent;
}

nlohmann::json sweep_request_json(SweepRequest r) {
  if (!r.config.empty()) r.config = std::filesystem::absolute(r.config).string();
  return r;
}

SweepRequest sweep_request_from(const std::string& dir) {
  const std::filesystem::path file = std::filesystem::path(dir) / "sweep_options.json";
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("--resume {}: {} missing: not a sweep directory", dir, file.string()));
  SweepRequest o;
  try {
    nlohmann::json::parse(in).get_to(o);
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: malformed ({})", file.string(), e.what()));
  }
  return o;
}

SweepPlan plan_sweep(const SweepRequest& o, std::size_t cores) {
  SweepPlan plan;
  if (o.pressures.empty()) throw InputError("--pressures: need a non-empty comma-separated list of target pressures > 0");
  plan.pressures = pressure_list("--pressures", o.pressures);
  plan.pressures_2d = o.pressures_2d.empty() ? plan.pressures : pressure_list("--pressures-2d", o.pressures_2d);
  for (const auto& item : split_list("--alpha", o.alpha)) {
    const double a = parse_number("--alpha", item);
    if (!(a >= 0.0 && a <= 1.0)) throw InputError(fmt::format("--alpha: {}: must lie in [0, 1]", item));
    plan.alphas.push_back(a);
  }
  for (const auto& item : split_list("--dims", o.dims)) {
    if (item != "2" && item != "3") throw InputError(fmt::format("--dims: '{}': allowed are 2 and 3", item));
    plan.dims.push_back(item == "2" ? 2 : 3);
  }
  for (const auto& item : split_list("--friction", o.friction)) {
    if (item != "off" && item != "on") throw InputError(fmt::format("--friction: '{}': allowed are off and on", item));
    plan.friction.push_back(item == "on");
  }
  if (o.seeds < 1) throw InputError(fmt::format("--seeds {}: need at least 1 seed", o.seeds));
  if (o.N < 1) throw InputError(fmt::format("--N {}: need at least one grain", o.N));
  if (o.max_steps < 0) throw InputError(fmt::format("--max-steps {}: must be >= 1 (or 0: prepare's default)", o.max_steps));
  if (o.jobs < 0) throw InputError(fmt::format("--jobs {}: must be >= 1 (or 0: one per available core)", o.jobs));
  io::Model model = read_model(o.config, {});
  model.config.finish();  // the same checks as prepare's, before anything runs
  for (int dim : plan.dims)
    for (double p : plan.of_dim(dim))
      require_within_model(model, dim, p, BlowUpLimits{}.max_overlap_ratio,
                           dim == 2 && !o.pressures_2d.empty() ? "pressures-2d" : "pressures");
  std::set<std::string> names;
  for (int dim : plan.dims)
    for (bool frictional : plan.friction)
      for (double p : plan.of_dim(dim))
        for (long long seed = 1; seed <= o.seeds; ++seed) {
          SweepRun r;
          r.dim = dim;
          r.frictional = frictional;
          r.p_target = p;
          r.seed = static_cast<std::uint64_t>(seed);
          r.name = fmt::format("{}d_{}_p{}_s{}", dim, frictional ? "on" : "off", pressure_label(p), seed);
          if (!names.insert(r.name).second)
            throw InputError(fmt::format("--pressures: {} is too close to another pressure (same run name {}); they must "
                                         "differ in the first 6 digits",
                                         p, r.name));
          plan.runs.push_back(r);
        }
  plan.jobs = o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : cores;
  const double at_once = static_cast<double>(std::min(plan.jobs, plan.runs.size()));
  require_memory(fmt::format("--N {} with {} prepare runs at once", o.N, at_once),
                 at_once * system_memory(static_cast<double>(o.N), 3));
  return plan;
}

std::vector<std::string> prepare_arguments(const SweepRequest& o, const SweepRun& r, const std::filesystem::path& dir) {
  std::vector<std::string> a{"prepare", "--N", std::to_string(o.N), "--dim", std::to_string(r.dim),
                             "--p", fmt::format("{:.17g}", r.p_target), "--protocol", o.protocol,
                             "--friction", r.frictional ? "on" : "off", "--relaxer", o.relaxer,
                             "--seed", std::to_string(r.seed), "--out", dir.string()};
  if (!o.config.empty()) a.insert(a.end(), {"--config", std::filesystem::absolute(o.config).string()});
  if (o.max_steps > 0) a.insert(a.end(), {"--max-steps", std::to_string(o.max_steps)});
  return a;
}

std::string run_error_message(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, found, last;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.find("error") != std::string::npos || line.find("failure") != std::string::npos) found = line;
  }
  std::string message = found.empty() ? last : found;
  for (const char* prefix : {"granpack: error: ", "granpack: physics failure: "})
    if (message.rfind(prefix, 0) == 0) message.erase(0, std::strlen(prefix));
  return message;
}

void read_run(SweepRun& r, const std::filesystem::path& dir, const RunEnd& outcome) {
  r.exit_code = outcome.exit_code;
  const std::filesystem::path summary = dir / "summary.json";
  if (std::filesystem::exists(summary)) {
    try {
      std::ifstream in(summary);
      const nlohmann::json j = nlohmann::json::parse(in);
      r.p = j.at("p");
      r.phi = j.at("phi");
      r.Z = j.at("Z");
      r.Z_nonrattler = j.at("Z_nonrattler");
      r.rattler_fraction = j.at("rattler_fraction");
      r.unbalanced_force_ratio = j.at("unbalanced_force_ratio");
      r.steps = j.at("steps");
      r.wall_s = j.at("wall_s");
      r.converged = j.at("converged");
      r.measured = true;
    } catch (const std::exception& e) {
      r.note = fmt::format("unreadable summary.json: {}", e.what());
    }
  }
  if (outcome.exit_code != 0) {
    r.converged = false;
    const std::string why = run_error_message(dir / "output.log");
    if (!outcome.started)
      r.note = "could not start the prepare process";
    else if (outcome.exit_code < 0)
      r.note = fmt::format("killed by signal {}", -outcome.exit_code);
    else
      r.note = fmt::format("exit {}: {}", outcome.exit_code, why);
  } else if (!r.measured && r.note.empty()) {
    r.note = "exit 0 but no summary.json";
  } else if (!r.converged && r.note.empty()) {
    r.note = "summary.json says not converged";
  }
  if (!r.note.empty()) r.note += " (excluded from the means)";
  if (!r.measured) r.wall_s = outcome.wall_s;
}

nlohmann::json sweep_settings_json(const SweepRequest& o, const SweepPlan& plan) {
  nlohmann::json friction = nlohmann::json::array();
  for (bool f : plan.friction) friction.push_back(f ? "on" : "off");
  return {{"pressures", plan.pressures}, {"pressures_2d", plan.pressures_2d}, {"seeds", o.seeds}, {"dims", plan.dims},
          {"friction", friction},         {"N", o.N},           {"relaxer", o.relaxer},
          {"protocol", o.protocol},       {"jobs", plan.jobs},  {"config", o.config},
          {"max_steps", o.max_steps},
          {"alpha", plan.alphas},
          {"alpha_note", "recorded only: the elastic moduli at these alpha are computed later (granpack moduli)"},
          {"seed_values", fmt::format("1..{}", o.seeds)}};
}

}  // namespace granpack
