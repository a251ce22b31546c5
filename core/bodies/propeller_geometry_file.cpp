// Reading a propeller geometry file (TOML: the top-level keys, [offsets], [table]) into a
// PropellerGeometry; errors carry the file, the line and the key.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/base/errors.hpp"
#include "core/bodies/propeller.hpp"
#include "core/bodies/propeller_checks.hpp"
#include "core/scene/toml_reader.hpp"

namespace propice {

namespace {

// Unknown keys first: a misspelt key would otherwise surface as a "required" error.
void rejectUnknownKeys(const toml::table& table, const TableReader& reader,
                       const std::vector<std::string>& allowed) {
  const std::set<std::string> ok(allowed.begin(), allowed.end());
  for (const auto& [k, v] : table) {
    const std::string key(k.str());
    if (!ok.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(reader.where(key), "unknown key; allowed here: " + list);
    }
  }
}

}  // namespace

PropellerGeometry loadPropellerGeometry(const std::string& path) {
  return parsePropellerGeometry(readTextFile(path), path);
}

PropellerGeometry parsePropellerGeometry(const std::string& tomlText, const std::string& path) {
  const toml::table root = parseTomlText(tomlText, path);
  TableReader top(root, path, "");
  rejectUnknownKeys(root, top,
                    {"name", "blades", "diameter", "hub_diameter", "hub_length", "section_family",
                     "min_tip_chord_D", "offsets", "table"});
  PropellerGeometry g;
  g.sourcePath = path;
  g.name = top.string("name", std::nullopt);
  g.blades = static_cast<int>(top.integer("blades", std::nullopt, 1, 20));
  g.diameter = top.number("diameter", std::nullopt, 0, 100, true);
  g.hubDiameter = top.number("hub_diameter", std::nullopt, 0, g.diameter, true);
  g.hubLength = top.number("hub_length", std::nullopt, 0, 10 * g.diameter, true);
  const std::string family = top.string("section_family", std::nullopt, {"naca66_a08", "offsets"});
  g.family = family == "offsets" ? SectionFamily::Offsets : SectionFamily::Naca66a08;
  g.minTipChordD = top.number("min_tip_chord_D", 0.02, 0, 0.5, true);

  std::optional<TableReader> offsets = top.table("offsets");
  if (g.family == SectionFamily::Offsets) {
    if (!offsets) {
      throw InputError(top.where("offsets"),
                       "is required (a table [offsets] with sc, y_face, y_back) when "
                       "section_family = \"offsets\"");
    }
    const toml::table& t = *root["offsets"].as_table();
    rejectUnknownKeys(t, *offsets, {"sc", "y_face", "y_back", "scaled_by_thickness"});
    g.offsets.sc = offsets->numberArray("sc", true);
    g.offsets.yFace = offsets->numberArray("y_face", true);
    g.offsets.yBack = offsets->numberArray("y_back", true);
    g.offsets.scaledByThickness = offsets->boolean("scaled_by_thickness", true);
    offsets->finish();
  } else if (offsets) {
    throw InputError(top.where("offsets"),
                     "is only used with section_family = \"offsets\"; remove it");
  }

  std::optional<TableReader> table = top.table("table");
  if (!table) {
    throw InputError(top.where("table"),
                     "is required (a table [table] with arrays r_R, c_D, P_D, skew_deg, rake_D, "
                     "t_c, f_c)");
  }
  const toml::table& t = *root["table"].as_table();
  rejectUnknownKeys(t, *table, {"r_R", "c_D", "P_D", "skew_deg", "rake_D", "t_c", "f_c"});
  const bool usesThickness = g.family == SectionFamily::Naca66a08 || g.offsets.scaledByThickness;
  const bool usesCamber = g.family == SectionFamily::Naca66a08;
  const std::vector<double> rR = table->numberArray("r_R", true);
  auto column = [&](const char* key, bool required, bool used) {
    if (!used && table->has(key)) {
      throw InputError(table->where(key),
                       std::string(key) == "f_c"
                           ? "is not used with section_family = \"offsets\" (the offsets "
                             "carry the camber); remove it"
                           : "is not used when offsets.scaled_by_thickness = false (the "
                             "offsets are fractions of chord); remove it");
    }
    std::vector<double> v = table->numberArray(key, required && used);
    if (v.empty()) v.assign(rR.size(), 0.0);
    if (v.size() != rR.size()) {
      throw InputError(table->where(key), "has " + std::to_string(v.size()) +
                                              " values but r_R has " + std::to_string(rR.size()) +
                                              "; all table arrays must have equal lengths");
    }
    return v;
  };
  const auto cD = column("c_D", true, true);
  const auto pD = column("P_D", true, true);
  const auto skew = column("skew_deg", false, true);
  const auto rake = column("rake_D", false, true);
  const auto tc = column("t_c", true, usesThickness);
  const auto fc = column("f_c", false, usesCamber);
  table->finish();
  top.finish();
  for (std::size_t i = 0; i < rR.size(); ++i) {
    g.stations.push_back({rR[i], cD[i], pD[i], skew[i], rake[i], tc[i], fc[i]});
  }
  // Cross-field errors carry the line of the key they name.
  checkPropellerGeometry(g, [&](const std::string& key) {
    const auto dot = key.find('.');
    if (dot == std::string::npos) return top.where(key);
    const std::string head = key.substr(0, dot), rest = key.substr(dot + 1);
    if (head == "table") return table->where(rest);
    if (head == "offsets" && offsets) return offsets->where(rest);
    return top.where(key);
  });
  return g;
}

}  // namespace propice
