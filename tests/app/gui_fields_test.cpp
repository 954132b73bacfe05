// The window's one list of editable fields (app/gui_fields.hpp): every field a script can set is
// one the window's rows edit, every solver option of every field list is among them, each
// field's example value applies and changes what it names, and a bad value changes nothing.
#include "app/gui_fields.hpp"

#include <gtest/gtest.h>

#include <set>

#include "app/gui_script.hpp"
#include "engine/opt/baseline_solvers.hpp"
#include "engine/opt/reference_solvers.hpp"

namespace egompc::app {
namespace {

using namespace egompc::engine;

TEST(GuiFields, EveryFieldsExampleAppliesThroughTheOneSetterAndChangesWhatItNames) {
  ASSERT_GT(edit_fields().size(), 60u);
  std::set<std::string> names;
  Json script = Json::array();
  for (const EditField& f : edit_fields()) {
    EXPECT_TRUE(names.insert(f.name).second) << "a field listed twice: " << f.name;
    EXPECT_FALSE(f.help.empty()) << f.name;
    Scene scene = default_scene();
    ViewSettings view;
    const Json before = to_json(scene);
    set_edit_field(scene, view, f.name, f.example);
    if (f.scene) EXPECT_NE(to_json(scene), before) << f.name << " = " << f.example.dump();
    else EXPECT_FALSE(view == ViewSettings{}) << f.name << " = " << f.example.dump();
    script.push_back({{"action", "set"}, {"field", f.name}, {"value", f.example}});
  }
  EXPECT_NO_THROW(validate_script(script, "all_fields.json")) << "a script may set every field of the list";
}

// The solver options come from the options' field lists: none is missing from the window.
TEST(GuiFields, EverySolverOptionOfEveryFieldListIsAnEditableField) {
  std::vector<std::string> expected;
  const auto add = [&](const std::string& prefix, const auto& fields) {
    for (const auto& f : fields) expected.push_back(prefix + "." + f.key);
  };
  add("solver.ego", ego_option_fields());
  add("solver.ego.kriging", kriging_option_fields());
  add("solver.ego.ars", ars_option_fields());
  add("solver.mppi", mppi_option_fields());
  add("solver.cem", cem_option_fields());
  add("solver.gradient", gradient_option_fields());
  add("solver.subplex", subplex_option_fields());
  add("solver.reference", reference_option_fields());
  EXPECT_GT(expected.size(), 50u);
  for (const std::string& name : expected) EXPECT_NO_THROW(edit_field(name)) << name;
}

TEST(GuiFields, ABadValueNamesTheFieldAndChangesNothing) {
  Scene scene = default_scene();
  ViewSettings view;
  const Json before = to_json(scene);
  const auto message = [&](const std::string& field, const Json& v) {
    try {
      set_edit_field(scene, view, field, v);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message("solver.cem.smoothing", 1.0), "value: solver.cem.smoothing: must be < 1, got 1");
  EXPECT_EQ(message("solver.cem.min_std", 1.5), "value: solver.cem.min_std: must be <= 1, got 1.5") << "a cross-field rule";
  EXPECT_EQ(message("h", 30), "horizon.h: the decision vector has m*h = 30 coordinates; at most 20 are supported");
  EXPECT_EQ(message("goal", Json{1}), "value: expected [x, y], got an array of 1");
  EXPECT_EQ(message("solver.ego.trust_regon", 1), "field: unknown field \"solver.ego.trust_regon\" (did you mean \"solver.ego.trust_region\"?)");
  EXPECT_EQ(message("ei_scale", "db"), "value: expected one of \"auto\", \"linear\", \"log\", got \"db\"");
  EXPECT_EQ(to_json(scene), before);
  EXPECT_TRUE(view == ViewSettings{});
  // "mode" resets EGO's options to the preset's; the other fields keep them.
  set_edit_field(scene, view, "solver.ego.iterations", 3);
  set_edit_field(scene, view, "mode", "ml");
  EXPECT_EQ(scene.solver.ego.trust_region, 0.25);
  EXPECT_EQ(scene.solver.ego.iterations, 10);
}

}  // namespace
}  // namespace egompc::app
