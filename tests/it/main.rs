//! The integration tests, one binary (one link instead of one per file): each module is one
//! file named after what it proves. `common` runs the binary and builds small 2D scenes,
//! `common3d` builds 3D scenes and compares the engine with `lmp`; every test that needs `lmp`
//! goes through `common::lmp_or_skip`. Run one file's tests with
//! `cargo test --test it MODULE::` (e.g. `cargo test --test it fit_twin_experiment::`).
//! The tests that only re-read shipped data are the `shipped` binary.

mod common;
mod common3d;

mod cli_errors_exit_2;
mod dem_cell_list_equals_brute_force;
mod dem_cell_list_equals_brute_force_3d;
mod dem_deposit_resume_is_byte_identical;
mod dem_engine_3d_has_only_requested_terms;
mod dem_engine_has_only_requested_terms;
mod dem_fire_and_wedge;
mod dem_lattice_generator_has_no_overlaps;
mod dem_matches_lammps_binary;
mod dem_pile_3d_balances_weight;
mod dem_pile_balances_weight;
mod dem_safety_stops_blowups;
mod dem_sliding_disk_rolls_at_two_thirds;
mod dem_sliding_sphere_rolls_at_five_sevenths;
mod depth_profile_binning;
mod ensemble_binned_max_by_hand;
mod ensemble_reads_the_sweep_layout;
mod equilibrium_rules_say_what_they_mean;
mod fc_by_diameter_by_hand;
mod figures_quick_runs_from_anywhere;
mod fit_bad_inputs_exit_2;
mod fit_compare_prefers_true_law;
mod fit_feeds_predict;
mod fit_noise_free_recovery;
mod fit_reads_dem_lammps_and_lab_files;
mod fit_robust_loss_and_bootstrap;
mod fit_says_what_it_did;
mod fit_twin_experiment;
mod fit_weights_cover_the_truth;
mod force_network_3d_wall_down_by_hand;
mod friction_sweep_skips_unfinished_folders;
mod hard_cases_stay_stable;
mod lab_fit_reports_mm_and_g;
mod labels_are_true_to_the_run;
mod lammps_batch_runs_and_ingests;
mod lammps_chunked_deposition_matches_engine;
mod lammps_deck_cli;
mod lammps_deposit2d_deck_reruns_deposition;
mod lammps_deposit3d_deck_reruns_deposition;
mod lammps_deposit_balances;
mod lammps_ingest_roundtrip;
mod lammps_scene_deck_reruns_scene;
mod lammps_scene_deck_reruns_scene_3d;
mod lane_kernel_gives_scalar_bits;
mod layers_point_one_way;
mod lmp_tests_use_the_one_gate;
mod mechanism_figures_skip_missing_data;
mod native_and_lammps_small_ensembles_agree;
mod nc_fit_recovers_a_and_b;
mod oblique_spinning_collision_matches_lammps;
mod outputs_lose_nothing;
mod predict_matches_closed_form;
mod renamed_columns_are_input_errors;
mod replicate_fit_flags_single_replicate;
mod replicate_intervals_cover_truth;
mod replicate_joint_fit_across_diameters;
mod restitution_3d_matches_lammps;
mod restitution_matches_lammps;
mod resume_finished_run_changes_nothing;
mod rolling_and_twisting_resistance_match_lammps;
mod rotation_decomposition_adds_up;
mod run_folder_is_a_unit;
mod scaling_slope_is_minus_one;
mod scene_mistakes_exit_2;
mod settling_pile_3d_matches_lammps;
mod solvers_converge_at_their_order;
mod spinning_sphere_hits_cylinder_wall_and_floor_like_lammps;
mod sweep_shards_and_resumes;
mod threads_and_progress_tell_the_truth;
mod threads_give_identical_bytes;
mod wall_rotation_share_and_reversals;
mod wedge3d_finds_the_constructed_rise;
mod wedge3d_packing_is_in_equilibrium;
mod wedge_wall_disk_rises;
