//! The FMI 2.0 tests, one binary (`cargo test --test fmi`; one subject: `cargo test --test fmi
//! state::`). Every suite uses the one harness in [`harness`]: tests of the generic glue run the
//! fake model (`Fmu<Fake>`, through the glue's functions), tests of the bearing FMU run
//! `Fmu<BearingFmu>` through the very C symbols bearing.so exports.
//!
//! A new FMI test goes into the module of its subject; a new subject gets a module here.
//! tests/fmi_allocation.rs is apart because it installs its own global allocator; the physics
//! without FMI is tested in tests/model/.

mod harness;

mod bearing_fmu;
mod checked;
mod fuzz;
mod instances;
mod lifecycle;
mod logging;
mod model_description;
mod panic;
mod realism;
mod state;
mod state_machine;
mod step;
mod values;
