"""Regenerates tests/scenarios/malformed/*.toml from assets/scenario_b.toml.

Each case changes the shipped scenario B in one place. Its first two lines state what
loading it must say: the dotted key (or `parse` for TOML/schema errors, which toml reports
with their own line) and the 1-based line of that key in the file, and a fragment of the
message. tests/it/malformed_scenarios.rs loads every file through the library and the `wsm`
binary and checks exactly that.

    python3 tests/scenarios/make_malformed.py
"""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BASE = (ROOT / "assets" / "scenario_b.toml").read_text()

# (file stem, [(old, new) replacements], key, line needle, message fragment)
# The line needle is a text found on the line the error must name (after the edit).
CASES = [
    # --- workstation geometry ---
    ("hole_behind_panel", [("position = [0.80, 0.10, 1.00]", "position = [0.90, 0.10, 1.00]")], "holes[0].position", "[0.90, 0.10", "not on the panel's face"),
    ("hole_in_front_of_panel", [("position = [0.80, -0.10, 1.15]", "position = [0.70, -0.10, 1.15]")], "holes[1].position", "[0.70, -0.10", "not on the panel's face"),
    ("hole_below_belt_top", [("position = [0.80, 0.10, 1.00]", "position = [0.80, 0.10, 0.60]")], "holes[0].position", "[0.80, 0.10, 0.60]", "not on the panel"),
    ("hole_above_panel_top", [("position = [0.80, 0.10, 1.00]", "position = [0.80, 0.10, 1.70]")], "holes[0].position", "[0.80, 0.10, 1.70]", "not on the panel"),
    ("hole_off_panel_width", [("position = [0.80, -0.10, 1.15]", "position = [0.80, -0.70, 1.15]")], "holes[1].position", "-0.70", "off the panel"),
    ("panel_not_at_far_edge", [("depth = 0.80", "depth = 0.40")], "holes[0].position", "[0.80, 0.10, 1.00]", "x = front_x + depth = 0.4"),
    ("hole_normal_into_panel", [("normal = [-1.0, 0.0, 0.0]", "normal = [1.0, 0.0, 0.0]")], "holes[0].normal", "normal = [1.0", "away from the panel's outward normal"),
    ("hole_normal_not_unit", [("normal = [-1.0, 0.0, 0.0]", "normal = [-2.0, 0.0, 0.0]")], "holes[0].normal", "normal = [-2.0", "unit vector"),
    ("hole_normal_sideways", [("normal = [-1.0, 0.0, 0.0]\n\n[tool]", "normal = [0.0, 1.0, 0.0]\n\n[tool]")], "holes[1].normal", "normal = [0.0, 1.0", "away from the panel's outward normal"),
    ("hole_position_nan", [("position = [0.80, 0.10, 1.00]", "position = [nan, 0.10, 1.00]")], "holes[0].position", "[nan,", "finite"),
    ("no_holes", [("[[holes]]\nname = \"hole_1\"\nposition = [0.80, 0.10, 1.00]\nnormal = [-1.0, 0.0, 0.0]\n\n[[holes]]\nname = \"hole_2\"\nposition = [0.80, -0.10, 1.15]\nnormal = [-1.0, 0.0, 0.0]\n", ""), ("[scenario]", "holes = []\n\n[scenario]")], "holes", "holes = []", "at least one hole"),
    ("panel_top_below_belt", [("top = 1.50", "top = 0.70")], "panel.top", "top = 0.70", "not above the belt top"),
    ("negative_belt_depth", [("depth = 0.80", "depth = -0.80")], "conveyor.depth", "depth = -0.80", "outside"),
    ("belt_height_inf", [("height = 0.75", "height = inf")], "conveyor.height", "height = inf", "outside"),
    ("belt_on_the_moon", [("front_x = 0.0", "front_x = 1000.0")], "conveyor.front_x", "front_x = 1000.0", "outside"),
    ("panel_a_wall", [("thickness = 0.02", "thickness = 2.0")], "panel.thickness", "thickness = 2.0", "outside"),
    ("panel_zero_width", [("width = 1.0", "width = 0.0")], "panel.width", "width = 0.0", "outside"),
    ("tool_1e6_kg", [("mass = 2.0", "mass = 1e6")], "tool.mass", "mass = 1e6", "hand-held"),
    ("tool_negative_mass", [("mass = 2.0", "mass = -2.0")], "tool.mass", "mass = -2.0", "outside"),
    ("tool_radius_5_m", [("radius = 0.025", "radius = 5.0")], "tool.radius", "radius = 5.0", "outside"),
    ("tool_tip_at_handle", [("tip_offset = [0.17678, 0.0, -0.17678]", "tip_offset = [0.0, 0.0, 0.0]")], "tool.tip_offset", "tip_offset = [0.0", "from the handle"),
    ("tool_3_m_long", [("tip_offset = [0.17678, 0.0, -0.17678]", "tip_offset = [3.0, 0.0, 0.0]")], "tool.tip_offset", "tip_offset = [3.0", "from the handle"),
    ("tool_com_far_away", [("com_offset = [0.0707, 0.0, -0.0424]", "com_offset = [2.0, 0.0, 0.0]")], "tool.com_offset", "com_offset = [2.0", "beyond the tool"),
    ("holder_inside_belt", [("holder_position = [-0.15, -0.40, 0.95]", "holder_position = [0.40, 0.0, 0.50]")], "tool.holder_position", "holder_position = [0.40", "inside the belt"),
    ("holder_under_ground", [("holder_position = [-0.15, -0.40, 0.95]", "holder_position = [-0.15, -0.40, -0.5]")], "tool.holder_position", "holder_position = [-0.15, -0.40, -0.5]", "above the ground"),
    ("holder_out_of_reach", [("holder_position = [-0.15, -0.40, 0.95]", "holder_position = [-0.15, -5.40, 0.95]")], "tool.holder_position", "-5.40", "out of any worker's reach"),
    ("stance_origin_nan", [("origin = [-0.45, -0.35, 0.0]", "origin = [nan, -0.35, 0.0]")], "stance.origin", "origin = [nan", "finite"),
    # --- timeline: durations, hangs ---
    ("hold_1e6_s", [("hold = 2.0", "hold = 1e6")], "timeline.hold", "hold = 1e6", "outside"),
    ("negative_gaze_shift", [("transfer = 1.0", "transfer = 1.0\ngaze_shift = -0.5")], "timeline.gaze_shift", "gaze_shift = -0.5", "outside"),
    ("approach_distance_100", [("approach_distance = 0.05", "approach_distance = 100.0")], "timeline.approach_distance", "approach_distance = 100.0", "outside"),
    ("zero_reach_time", [("reach = 2.0", "reach = 0.0")], "timeline.reach", "reach = 0.0", "outside"),
    ("negative_settle", [("settle = 0.5", "settle = -0.5")], "timeline.settle", "settle = -0.5", "outside"),
    ("activity_too_long", [("hold = 2.0", "hold = 30.0"), ("settle = 0.5", "settle = 10.0"), ("reach = 2.0", "reach = 10.0"), ("grasp = 0.5", "grasp = 10.0"), ("approach = 1.5", "approach = 10.0"), ("insert = 0.5", "insert = 10.0"), ("transfer = 1.0", "transfer = 10.0")], "timeline", "[timeline]", "more than the 120 s"),
    # --- thresholds ---
    ("eps_p_zero", [("eps_p = 0.05 ", "eps_p = 0.0 ")], "thresholds.eps_p", "eps_p = 0.0", "outside"),
    ("eps_r_nan", [("eps_r_deg = 10.0", "eps_r_deg = nan")], "thresholds.eps_r_deg", "eps_r_deg = nan", "outside"),
    ("foot_tilt_negative", [("foot_tilt_deg = 5.0", "foot_tilt_deg = -5.0")], "thresholds.foot_tilt_deg", "foot_tilt_deg = -5.0", "outside"),
    ("grasp_tolerance_huge", [("grasp_tolerance = 0.05", "grasp_tolerance = 3.0")], "thresholds.grasp_tolerance", "grasp_tolerance = 3.0", "outside"),
    # --- population ---
    ("heights_reversed", [("heights = { min = 1.50, max = 1.95, count = 10 }", "heights = { min = 1.95, max = 1.50, count = 10 }")], "population.heights.max", "min = 1.95, max = 1.50", "not above min"),
    ("bmis_zero_count", [("bmis = { min = 16.0, max = 34.0, count = 10 }", "bmis = { min = 16.0, max = 34.0, count = 0 }")], "population.bmis.count", "count = 0", "1 to 1000"),
    ("grid_100000_squared", [("heights = { min = 1.50, max = 1.95, count = 10 }", "heights = { min = 1.50, max = 1.95, count = 100000 }")], "population.heights.count", "count = 100000", "1 to 1000"),
    ("grid_too_large", [("heights = { min = 1.50, max = 1.95, count = 10 }", "heights = { min = 1.50, max = 1.95, count = 200 }"), ("bmis = { min = 16.0, max = 34.0, count = 10 }", "bmis = { min = 16.0, max = 34.0, count = 200 }")], "population", "[population]", "at most 10000"),
    ("height_3_m", [("heights = { min = 1.50, max = 1.95, count = 10 }", "heights = [1.50, 3.0]")], "population.heights", "heights = [1.50, 3.0]", "height"),
    ("bmi_5", [("bmis = { min = 16.0, max = 34.0, count = 10 }", "bmis = [5.0, 20.0]")], "population.bmis", "bmis = [5.0", "BMI"),
    ("heights_unsorted", [("heights = { min = 1.50, max = 1.95, count = 10 }", "heights = [1.75, 1.60]")], "population.heights", "heights = [1.75, 1.60]", "increase strictly"),
    ("heights_empty_list", [("heights = { min = 1.50, max = 1.95, count = 10 }", "heights = []")], "population.heights", "heights = []", "empty"),
    ("unknown_reference", [('sex = "male"', 'sex = "male"\nreference = "ansur_1912"')], "population.reference", 'reference = "ansur_1912"', "unknown reference population"),
    ("female_share_one_sex", [('sex = "male"', 'sex = "male"\nfemale_share = 0.4')], "population.female_share", "female_share = 0.4", "only meaningful"),
    ("female_share_above_1", [('sex = "male"', 'sex = "both"\nfemale_share = 1.4')], "population.female_share", "female_share = 1.4", "not in [0, 1]"),
    ("percentiles_without_reference", [("heights = { min = 1.50, max = 1.95, count = 10 }", "heights = { percentiles = [5, 95], count = 5 }")], "population.heights.percentiles", "percentiles = [5, 95]", "need a reference population"),
    ("percentile_beyond_data", [("heights = { min = 1.50, max = 1.95, count = 10 }", "heights = { percentiles = [1, 95], count = 5 }"), ('sex = "male"', 'sex = "both"\nreference = "nhanes_2021_2023"')], "population.heights.percentiles", "percentiles = [1, 95]", "outside the percentiles 5–95"),
    ("percentiles_reversed", [("bmis = { min = 16.0, max = 34.0, count = 10 }", "bmis = { percentiles = [95, 5], count = 5 }"), ('sex = "male"', 'sex = "male"\nreference = "nhanes_2021_2023"')], "population.bmis.percentiles", "percentiles = [95, 5]", "is not above"),
    ("heights_not_an_axis", [("heights = { min = 1.50, max = 1.95, count = 10 }", "heights = \"tall\"")], "parse", "heights = \"tall\"", "a list of values such as"),
    ("unknown_sex", [("sex = \"male\"", "sex = \"robot\"")], "parse", "sex = \"robot\"", "robot"),
    # --- controller ---
    ("negative_com_gain", [("com_gain = 200.0", "com_gain = -200.0")], "controller.com_gain", "com_gain = -200.0", "outside"),
    ("hand_weight_nan", [("hand_weight = 100.0", "hand_weight = nan")], "controller.hand_weight", "hand_weight = nan", "outside"),
    ("head_gain_inf", [("head_gain = 500.0", "head_gain = inf")], "controller.head_gain", "head_gain = inf", "outside"),
    ("optimised_parameter_in_controller", [("head_weight = 100.0", "head_weight = 100.0\nposture_gain = 800.0")], "controller.posture_gain", "posture_gain = 800.0", "optimised"),
    ("qp_friction_zero", [("head_weight = 100.0", "head_weight = 100.0\n\n[controller.contact]\nfriction = 0.0")], "controller.contact.friction", "friction = 0.0", "outside"),
    ("bounds_horizon_negative", [("head_weight = 100.0", "head_weight = 100.0\n\n[controller.bounds]\ndt = -0.01")], "controller.bounds.dt", "dt = -0.01", "outside"),
    ("unknown_controller_key", [("head_weight = 100.0", "head_weight = 100.0\nhed_weight = 1.0")], "parse", "hed_weight", "hed_weight"),
    # --- search ---
    ("feet_dy_negative_range", [("feet_dy = [0.1, 0.6]", "feet_dy = [-0.3, -0.1]")], "search.feet_dy", "feet_dy = [-0.3, -0.1]", "outside"),
    ("range_reversed", [("hand_gain = [1000.0, 10000.0]", "hand_gain = [10000.0, 1000.0]")], "search.hand_gain", "hand_gain = [10000.0, 1000.0]", "low < high"),
    ("range_with_nan", [("torque_weight = [0.1, 10.0]", "torque_weight = [nan, 10.0]")], "search.torque_weight", "torque_weight = [nan", "low < high"),
    ("zero_gain_range", [("posture_gain = [250.0, 2500.0]", "posture_gain = [0.0, 2500.0]")], "search.posture_gain", "posture_gain = [0.0", "outside"),
    ("com_ref_off_the_feet", [("com_x_ref = [-0.5, 0.8]", "com_x_ref = [-0.5, 3.0]")], "search.com_x_ref", "com_x_ref = [-0.5, 3.0]", "outside"),
    ("seed_out_of_range", [("posture_gain = 250.0\nhand_gain = 6000.0", "posture_gain = 2.0\nhand_gain = 6000.0")], "search.seeds[0].posture_gain", "posture_gain = 2.0", "outside its range"),
    ("seed_unknown_parameter", [("legs_posture_weight = 10.0\n\n[simulation]", "legs_posture_weight = 10.0\narm_gain = 3.0\n\n[simulation]")], "search.seeds[0].arm_gain", "arm_gain = 3.0", "unknown parameter"),
    # --- simulation ---
    ("contact_settle_1e9", [("contact_settle = 0.1", "contact_settle = 1e9")], "simulation.contact_settle", "contact_settle = 1e9", "outside"),
    ("record_every_zero", [("record_every = 5", "record_every = 0")], "simulation.record_every", "record_every = 0", "outside"),
    ("dt_too_long", [("dt = 0.002", "dt = 0.05")], "simulation.physics.dt", "dt = 0.05", "not accurate"),
    ("dt_negative", [("dt = 0.002", "dt = -0.002")], "simulation.physics.dt", "dt = -0.002", "outside"),
    ("zero_solver_iterations", [("solver_iterations = 1", "solver_iterations = 0")], "simulation.physics.solver_iterations", "solver_iterations = 0", "outside"),
    ("friction_inf", [("solver_iterations = 1", "solver_iterations = 1\nfriction = inf")], "simulation.physics.friction", "friction = inf", "outside"),
    ("merge_locked_links_retired", [("solver_iterations = 1", "solver_iterations = 1\nmerge_locked_links = true")], "simulation.physics.merge_locked_links", "merge_locked_links = true", "retired"),
    ("locked_dof_unknown", [("contact_settle = 0.1 ", "locked_dofs = [\"left_toe_extension\", \"no_such\"]\ncontact_settle = 0.1 ")], "simulation.locked_dofs[1]", "no_such", "no DoF is named"),
    ("locked_dof_twice", [("contact_settle = 0.1 ", "locked_dofs = [\"left_toe_extension\", \"left_toe_extension\"]\ncontact_settle = 0.1 ")], "simulation.locked_dofs[1]", "locked_dofs", "twice"),
    # --- campaign ---
    ("unknown_algorithm", [("algorithm = \"mt-cma-me\"", "algorithm = \"ga\"")], "campaign.algorithm", "algorithm = \"ga\"", "unknown algorithm"),
    ("zero_evaluations", [("evaluations = 1000", "evaluations = 0")], "campaign.evaluations", "evaluations = 0", "at least one evaluation"),
    ("zero_checkpoint_period", [("checkpoint_every = 1 ", "checkpoint_every = 0 ")], "campaign.checkpoint_every", "checkpoint_every = 0", "outside"),
    ("record_bogus", [("record = [\"smallest\", \"largest\", \"middle\"]", "record = [\"smallest\", \"bogus\"]")], "campaign.record[1]", "bogus", "unknown `bogus`"),
    ("record_twice", [("record = [\"smallest\", \"largest\", \"middle\"]", "record = [\"middle\", \"middle\"]")], "campaign.record[1]", "record = [\"middle\", \"middle\"]", "twice"),
    # --- syntax and schema (toml names the line) ---
    ("syntax_error", [("depth = 0.80", "depth = = 0.80")], "parse", "depth = = 0.80", "depth"),
    ("unknown_top_level_table", [("[panel]", "[pannel]")], "parse", "[pannel]", "pannel"),
    ("wrong_type", [("mass = 2.0", "mass = \"heavy\"")], "parse", "mass = \"heavy\"", "mass"),
    ("missing_required_table", [("[stance]\norigin = [-0.45, -0.35, 0.0]    # feet midpoint = origin + (x_root, y_root)\n", "")], "parse", None, "stance"),
    # --- physics keys added later (appended: the numbers above stay) ---
    ("prediction_distance_zero", [("solver_iterations = 1", "solver_iterations = 1\nprediction_distance = 0.0")], "simulation.physics.prediction_distance", "prediction_distance = 0.0", "outside"),
    ("max_ccd_substeps_negative", [("solver_iterations = 1", "solver_iterations = 1\nmax_ccd_substeps = -1")], "parse", "max_ccd_substeps = -1", "max_ccd_substeps"),
    # --- switches retired once their speed-up was shown exact (appended) ---
    ("single_dynamics_pass_retired", [("contact_settle = 0.1 ", "single_dynamics_pass = false\ncontact_settle = 0.1 ")], "simulation.single_dynamics_pass", "single_dynamics_pass = false", "retired"),
]


def main() -> None:
    out = ROOT / "tests" / "scenarios" / "malformed"
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob("*.toml"):
        old.unlink()
    for i, (stem, edits, key, needle, fragment) in enumerate(CASES, 1):
        text = BASE
        for a, b in edits:
            if a not in text:
                raise SystemExit(f"{stem}: {a!r} not in scenario B")
            text = text.replace(a, b, 1)
        body = text
        header = ["", ""]  # placeholders: the line numbers count the two header lines
        lines = ("\n".join(header) + "\n" + body).splitlines()
        if needle is None:
            line = 0
        else:
            hits = [n for n, l in enumerate(lines, 1) if needle in l and n > 2]
            if not hits:
                raise SystemExit(f"{stem}: needle {needle!r} not found")
            line = hits[0]
        h1 = f"# expect: {key} line {line}"
        h2 = f"# message: {fragment}"
        (out / f"{i:03d}_{stem}.toml").write_text(h1 + "\n" + h2 + "\n" + body)
    print(f"{len(CASES)} malformed scenarios written to {out}")


if __name__ == "__main__":
    main()
