// `egompc options`: every solver option of a scene, with its defaults, range and meaning, as
// Markdown tables printed from the options' one field list (engine/io/options.hpp). The
// README's option tables are this output (a CLI test checks they are current).
#include <cstdio>
#include <sstream>
#include <string>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "engine/opt/baseline_solvers.hpp"
#include "engine/opt/reference_solvers.hpp"

namespace egompc::app {

using namespace egompc::engine;

namespace {

// "|" in a cell would end it.
std::string cell(std::string s) {
  for (std::size_t i = s.find('|'); i != std::string::npos; i = s.find('|', i + 2)) s.replace(i, 1, "\\|");
  return s;
}

// One table: a row per field, a default column per preset.
template <class T>
void table(std::ostringstream& out, const std::string& path, const std::string& what, const OptionFields<T>& fields,
           const std::vector<std::pair<std::string, T>>& presets) {
  out << "**`" << path << "`**: " << what << "\n\n| key |";
  for (const auto& p : presets) out << " " << p.first << " |";
  out << " values | meaning |\n|---|";
  for (std::size_t i = 0; i < presets.size(); ++i) out << "---|";
  out << "---|---|\n";
  for (const auto& f : fields) {
    out << "| `" << f.key << "` |";
    for (const auto& p : presets) out << " " << cell(option_value_text(p.second, f)) << " |";
    out << " " << cell(option_range_text(f)) << " | " << cell(f.help) << " |\n";
  }
  out << "\n";
}

}  // namespace

std::string options_markdown() {
  std::ostringstream out;
  const EgoOptions paper = paper_ego_options(), ml = ml_ego_options();
  table<EgoOptions>(out, "solver.ego", "EGO (`EgoOptions`, engine/opt/ego.hpp); `solver.mode` picks the preset",
                    ego_option_fields(), {{"paper", paper}, {"ml", ml}});
  table<KrigingOptions>(out, "solver.ego.kriging", "the Kriging model (`KrigingOptions`, engine/gp/kriging.hpp)",
                        kriging_option_fields(), {{"paper", paper.kriging}, {"ml", ml.kriging}});
  table<ArsOptions>(out, "solver.ego.ars", "adaptive random search of EI (`ArsOptions`)", ars_option_fields(),
                    {{"default", paper.ars}});
  table<MppiOptions>(out, "solver.mppi", "MPPI (`MppiOptions`, engine/opt/baseline_solvers.hpp)", mppi_option_fields(),
                     {{"default", MppiOptions{}}});
  table<CemOptions>(out, "solver.cem", "the cross-entropy method (`CemOptions`)", cem_option_fields(),
                    {{"default", CemOptions{}}});
  table<GradientOptions>(out, "solver.gradient", "gradient NMPC (`GradientOptions`)", gradient_option_fields(),
                         {{"default", GradientOptions{}}});
  table<SubplexOptions>(out, "solver.subplex", "multistart Subplex or BOBYQA (`SubplexOptions`)", subplex_option_fields(),
                        {{"default", SubplexOptions{}}});
  table<ReferenceOptions>(out, "solver.reference", "the `reference`, `grid` and `multistart` solvers (`ReferenceOptions`)",
                          reference_option_fields(), {{"default", ReferenceOptions{}}});
  std::string s = out.str();
  if (!s.empty()) s.pop_back();  // one newline at the end
  return s;
}

int options_command(int argc, char** argv, int first) {
  Args args("egompc options",
            "Every solver option a scene's \"solver\" object takes: its key, its defaults, the\n"
            "values it may take and what it does, as Markdown tables (the README's, generated here).",
            {}, 0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  std::fputs(options_markdown().c_str(), stdout);
  return 0;
}

}  // namespace egompc::app
