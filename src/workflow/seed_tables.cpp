#include "workflow/seed_tables.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "io/atomic_write.h"
#include "io/json_values.h"
#include "theory/statistics.h"

namespace granpack {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Quantities = std::map<std::string, double>;

void put(Quantities& q, const std::string& name, const json& value) {
  if (value.is_number()) q[name] = value.get<double>();
}

// Every number of `object` as <prefix>/<key>.
void put_numbers(Quantities& q, const std::string& prefix, const json& object) {
  if (!object.is_object()) return;
  for (const auto& [key, value] : object.items()) put(q, prefix + "/" + key, value);
}

bool has(const Quantities& q, const std::string& name) { return q.count(name) > 0; }

// The alpha of a theory file "<stem><alpha>.json" ("emt_alpha0.2.json" -> "0.2").
std::string alpha_of(const std::string& file, const std::string& stem) {
  return file.substr(stem.size(), file.size() - stem.size() - std::string(".json").size());
}

Quantities packing_quantities(const fs::path& dir, const std::string& sweep, const json& run) {
  Quantities q;
  for (const char* key : {"p", "phi", "Z", "Z_nonrattler", "rattler_fraction", "unbalanced_force_ratio", "wall_s"})
    put(q, key, run.value(key, json()));
  const std::string name = run.at("name");
  const json prepared = io::read_json_or_null(dir / sweep / "runs" / name / "summary.json");
  if (prepared.is_object() && prepared.contains("contacts_per_grain_histogram")) {
    const json& h = prepared.at("contacts_per_grain_histogram");
    for (std::size_t k = 1; k < h.size(); ++k)
      if (h[k].get<double>() > 0) {
        if (!has(q, "contacts_per_grain_min")) q["contacts_per_grain_min"] = static_cast<double>(k);
        q["contacts_per_grain_max"] = static_cast<double>(k);
      }
  }
  const json moduli = io::read_json_or_null(dir / "moduli" / sweep / name / "summary.json");
  if (moduli.is_object() && moduli.contains("linear")) {
    double wall = 0.0;
    std::size_t alphas = 0;
    for (const auto& [alpha, entry] : moduli.at("linear").items()) {
      put_numbers(q, "linear/" + alpha, entry);
      wall += entry.value("wall_s", 0.0);
      ++alphas;
    }
    if (alphas > 0) q["linear/mean_wall_s"] = wall / static_cast<double>(alphas);
    if (has(q, "linear/0/K") && has(q, "linear/1/K") && q["linear/0/K"] != 0.0 && q["linear/1/K"] != 0.0)
      q["linear/K_alpha0_over_alpha1"] = q["linear/0/K"] / q["linear/1/K"];
  }
  const fs::path theory = dir / "theory" / sweep / name;
  if (fs::is_directory(theory))
    for (const auto& entry : fs::directory_iterator(theory)) {
      const std::string file = entry.path().filename().string();
      const json j = io::read_json_or_null(entry.path());
      if (!j.is_object()) continue;
      if (file.starts_with("emt_alpha")) {
        const std::string alpha = alpha_of(file, "emt_alpha");
        put_numbers(q, "emt/" + alpha, j.value("moduli", json()));
      } else if (file.starts_with("scema_alpha")) {
        const std::string alpha = alpha_of(file, "scema_alpha"), prefix = "scema/" + alpha;
        put_numbers(q, prefix, j.value("prefactors_of_sqrt_strain", json()));
        for (const char* m : {"K", "mu"})
          if (has(q, prefix + "/" + m) && has(q, prefix + "/" + m + "_emt"))
            q[fmt::format("{}/{}_change", prefix, m)] = q[prefix + "/" + m] / q[prefix + "/" + m + "_emt"] - 1.0;
      } else if (file == "single_particle.json") {
        for (const json& r : j.value("results", json::array()))
          if (r.contains("alpha")) put_numbers(q, fmt::format("single_particle/{}", r.at("alpha").get<double>()), r);
      }
    }
  for (const auto& [name_, value] : Quantities(q)) {
    if (!name_.starts_with("emt/") || !name_.ends_with("/mu")) continue;
    const std::string alpha = name_.substr(4, name_.size() - 7);
    if (has(q, "linear/" + alpha + "/mu_affine"))
      q["affine_vs_emt/" + alpha] = std::abs(q["linear/" + alpha + "/mu_affine"] - value) / value;
  }
  return q;
}

// Mean and standard error of every quantity over `packings` (in their order).
json statistics(const std::vector<const Quantities*>& packings) {
  std::map<std::string, std::vector<double>> values;
  for (const Quantities* q : packings)
    for (const auto& [name, v] : *q)
      if (std::isfinite(v)) values[name].push_back(v);
  json out = json::object();
  for (const auto& [name, v] : values) {
    const theory::MeanSE s = theory::mean_and_standard_error(v);
    out[name] = {{"mean", io::finite_or_null(s.mean)}, {"standard_error", io::finite_or_null(s.standard_error)}, {"n", s.n}};
  }
  return out;
}

}  // namespace

json seed_tables(const fs::path& dir) {
  json out = json::object();
  for (const char* sweep : {"sweep3d", "sweep2d", "finite_size", "sweep_friction"}) {
    const json table = io::read_json_or_null(dir / sweep / "sweep.json");
    if (!table.is_object()) continue;
    std::vector<Quantities> packings;
    std::vector<double> targets;
    for (const json& run : table.at("runs"))
      if (run.value("converged", false)) {
        packings.push_back(packing_quantities(dir, sweep, run));
        targets.push_back(run.at("p_target").get<double>());
      }
    std::map<double, std::vector<const Quantities*>> groups;
    std::vector<const Quantities*> all;
    for (std::size_t k = 0; k < packings.size(); ++k) {
      groups[targets[k]].push_back(&packings[k]);
      all.push_back(&packings[k]);
    }
    json by_target = json::array();
    for (const auto& [p_target, members] : groups)
      by_target.push_back({{"p_target", p_target}, {"runs", members.size()}, {"quantities", statistics(members)}});
    out[sweep] = {{"by_p_target", by_target}, {"all", {{"runs", all.size()}, {"quantities", statistics(all)}}}};
  }
  return out;
}

void write_seed_tables(const fs::path& dir) {
  fs::create_directories(dir / "tables");
  io::write_text_atomically(dir / "tables" / "seeds.json", seed_tables(dir).dump(1) + "\n");
}

}  // namespace granpack
