//! The files of a run folder that another part of the project reads back, one serde struct
//! each, written and read through the same type ([`crate::io::typed`]): a missing or renamed
//! key or column is an input error naming the file and the key.
//!
//! - [`summary`]: `summary.json`, what a run did (written by `janssen simulate` and sweeps);
//! - [`record`]: `run.json`, what made a sweep's run and what it cost;
//! - [`deposit`]: `deposit.csv`, `deposit_wall_contacts.csv`, `readings.csv`, one row per
//!   insertion (per wall contact, per settled record);
//! - [`wall_stream`]: `fw_bins.csv`, `wall_track.csv`, `fw_stream.csv`;
//! - [`contacts`]: `contacts.csv`, every contact of a run's final state;
//! - [`snapshot`]: `wall_contacts_h{H}.csv`, `contacts_h{H}.csv`, every wall and grain–grain
//!   contact at a fill height.

pub mod contacts;
pub mod deposit;
pub mod record;
pub mod snapshot;
pub mod summary;
pub mod wall_stream;

pub use record::RunRecord;
pub use summary::RunSummary;
