//! Field validation (issue 16): the seeds' measured rail wear against railwear's, each site a
//! bundled `railwear simulate` case run to the seed's own horizon with the seed's inputs as
//! far as they are bundled (each case file states what stands in), compared on the quantity
//! the seed measured ([`spec::Quantity`]: lateral wear is not 45° wear).
//!
//! * [`spec`]: the validation file (`networks/validation.toml`): sites, measured points,
//!   acceptance bands, sources.
//! * [`run`]: each site's case with the measured rail tracked, to its last point; predicted
//!   values at the points by linear interpolation between wear steps.
//! * [`wheel_site`]: the fleets' measured wheel wear (distance to a limit) on the planner's
//!   reference wheel trajectory of a bundled scenario.
//! * The report (`validation.md`, tables, plots) is [`crate::report::validation_report`].
//!
//! One parameter set for every site: the case files' coefficients (the seeds' and the
//! standards', with their sources). Nothing is fitted; a miss is reported with its size.
//! Units: MGT (mega gross tonnes, tare + payload), mm, mm².

pub mod run;
pub mod spec;
pub mod wheel_site;

pub use run::{run_all, run_sites, PointResult, SiteResult, ValidationResults, ValidationRunError};
pub use spec::{FieldPoint, PointAt, Quantity, Site, ValidationFileError, ValidationSpec};
pub use wheel_site::{run_wheel_site, WheelMeasure, WheelSite, WheelSiteResult};
