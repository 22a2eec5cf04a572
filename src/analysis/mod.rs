//! The studies of the paper's questions, 2D and 3D (findings: docs/studies-2d.md,
//! docs/studies-3d.md): each reads run folders (through `dem`'s readers and `fit`'s
//! statistics) and returns typed tables; `figures` draws them with `plot`, `cli` prints them.
//!
//! - [`band`]: the fitted piecewise ⟨F_w⟩ against the measured wall friction, zone by zone;
//! - [`closing`]: readings for the continuum fit, φ and n_c(W) measured, n_c fitted;
//! - [`ensemble3d`]: the 3D ensembles' slope of ln(excess) vs ln D and the model curves;
//! - [`fc_diameter`]: F_c(D), the premise of the 1/D law, from the runs' wall stream;
//! - [`friction`]: the friction sweep's binned curves and maxima per μ;
//! - [`mechanism`]: the 3D mechanism from ensemble snapshots (wall forces by depth, rotation);
//! - [`mechanism_tables`]: the tables of `janssen ensemble mechanism`, written into one folder;
//! - [`network3d`]: 3D force networks from ensemble snapshots, the strongest 5 % and the share
//!   of them leaving the wall downward (paper Fig. 2c/d);
//! - [`open_question`]: why experiments see more: the deposition arms beside the paper's sets;
//! - [`wedge`]: the frictionless add-one test and its automatic finding (paper Fig. 4b);
//! - [`wedge3d`]: the same test with spheres in a cylinder, over several packings;
//! - [`rotation`]: the frictional add-one test, wall slip split into translation and rotation;
//! - [`study2d`]: the 2D studies of `janssen study`, from a scene or sweep to files and findings;
//! - [`tall_column`]: tall columns: wall friction and its decay length by depth, strong chains
//!   below 13σ, the wall force on grains as they are buried, the unrolled wall;
//! - [`threshold`]: the deposition's equilibrium threshold: cost against the change of the curve;
//! - [`network`]: contact-force networks and their strongest 5 % (paper Fig. 2c/d).

pub mod anatomy;
pub mod band;
pub mod closing;
pub mod ensemble3d;
pub mod fc_diameter;
pub mod friction;
pub mod mechanism;
pub mod mechanism_tables;
pub mod network;
pub mod network3d;
pub mod open_question;
pub mod rotation;
pub mod study2d;
pub mod tall_column;
pub mod threshold;
pub mod wedge;
pub mod wedge3d;
