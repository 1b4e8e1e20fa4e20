//! Robot-agnostic FMI 2.0 Co-Simulation layer.
//!
//! A model implements [`FmuModel`] (a [`VariableTable`] plus the code computing its
//! variables) and exports the 34 standard C functions with [`export_fmi2!`]. The layer
//! does the rest: the state machine, argument and value-reference checks, panic catching,
//! logging through `"%s"`, FMU state save/restore/serialization, and — from the same
//! table — modelDescription.xml and documentation/index.html. This is what an FMU links;
//! the packaging tools (archive writer, content GUID, `build-fmus`) are the crate
//! `fmu-packaging` (fmu/packaging).

pub mod controller_clock;
pub mod description_tool;
pub mod documentation;
pub mod entry_points;
pub mod export_macro;
pub mod fmi2_types;
pub mod fmu_state_serialization;
pub mod instance;
pub mod limit_values;
pub mod logger;
pub mod model;
pub mod model_description;
pub mod resource_uri;
pub mod state_machine;
pub mod table_builder;
pub mod variable;

pub use controller_clock::{ControllerClock, LazyController};
pub use export_macro::FMI2_CS_FUNCTIONS;
pub use limit_values::{limit_from_fmu, limit_to_fmu, NO_LIMIT};
pub use model::{read_real_array, write_real_array, FmuModel, ModelError, ModelInfo};
pub use table_builder::{Role, TableBuilder};
pub use variable::{
    Attributes, BaseType, Causality, Initial, SlotRange, Values, Variability, VariableTable,
};
