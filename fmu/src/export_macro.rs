//! [`export_fmi2!`]: exports the 34 FMI 2.0 Co-Simulation functions of one model type.

/// Exports every FMI 2.0 Co-Simulation function, with the standard's exact C signatures,
/// for the model type `$model` (which implements [`crate::FmuModel`]). Use once per cdylib.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case)]
            use super::*;
            use $crate::entry_points as ep;
            use $crate::fmi2_types::*;
            type M = $model;

            /// FMI 2.0 `fmi2GetTypesPlatform`.
            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                ep::get_types_platform()
            }
            /// FMI 2.0 `fmi2GetVersion`.
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                ep::get_version()
            }
            /// FMI 2.0 `fmi2SetDebugLogging`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2SetDebugLogging`, as documented on [`ep::set_debug_logging`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                logging_on: Fmi2Boolean,
                n_categories: usize,
                categories: *const Fmi2String,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2SetDebugLogging`'s FMI contract, which is `ep::set_debug_logging`'s.
                unsafe { ep::set_debug_logging::<M>(c, logging_on, n_categories, categories) }
            }
            /// FMI 2.0 `fmi2Instantiate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2Instantiate`, as documented on [`ep::instantiate`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instance_name: Fmi2String,
                fmu_type: Fmi2Type,
                fmu_guid: Fmi2String,
                fmu_resource_location: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                // SAFETY: the caller upholds `fmi2Instantiate`'s FMI contract, which is `ep::instantiate`'s.
                unsafe {
                    ep::instantiate::<M>(
                        instance_name,
                        fmu_type,
                        fmu_guid,
                        fmu_resource_location,
                        functions,
                        visible,
                        logging_on,
                    )
                }
            }
            /// FMI 2.0 `fmi2FreeInstance`.
            #[no_mangle]
            pub extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                ep::free_instance::<M>(c)
            }
            /// FMI 2.0 `fmi2SetupExperiment`.
            #[no_mangle]
            pub extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tolerance_defined: Fmi2Boolean,
                tolerance: Fmi2Real,
                start_time: Fmi2Real,
                stop_time_defined: Fmi2Boolean,
                stop_time: Fmi2Real,
            ) -> Fmi2Status {
                ep::setup_experiment::<M>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }
            /// FMI 2.0 `fmi2EnterInitializationMode`.
            #[no_mangle]
            pub extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                ep::enter_initialization_mode::<M>(c)
            }
            /// FMI 2.0 `fmi2ExitInitializationMode`.
            #[no_mangle]
            pub extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                ep::exit_initialization_mode::<M>(c)
            }
            /// FMI 2.0 `fmi2Terminate`.
            #[no_mangle]
            pub extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                ep::terminate::<M>(c)
            }
            /// FMI 2.0 `fmi2Reset`.
            #[no_mangle]
            pub extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                ep::reset::<M>(c)
            }
            /// FMI 2.0 `fmi2GetReal`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2GetReal`, as documented on [`ep::get_real`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Real,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2GetReal`'s FMI contract, which is `ep::get_real`'s.
                unsafe { ep::get_real::<M>(c, vr, nvr, value) }
            }
            /// FMI 2.0 `fmi2GetInteger`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2GetInteger`, as documented on [`ep::get_integer`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Integer,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2GetInteger`'s FMI contract, which is `ep::get_integer`'s.
                unsafe { ep::get_integer::<M>(c, vr, nvr, value) }
            }
            /// FMI 2.0 `fmi2GetBoolean`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2GetBoolean`, as documented on [`ep::get_boolean`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2GetBoolean`'s FMI contract, which is `ep::get_boolean`'s.
                unsafe { ep::get_boolean::<M>(c, vr, nvr, value) }
            }
            /// FMI 2.0 `fmi2GetString`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2GetString`, as documented on [`ep::get_string`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2String,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2GetString`'s FMI contract, which is `ep::get_string`'s.
                unsafe { ep::get_string::<M>(c, vr, nvr, value) }
            }
            /// FMI 2.0 `fmi2SetReal`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2SetReal`, as documented on [`ep::set_real`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Real,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2SetReal`'s FMI contract, which is `ep::set_real`'s.
                unsafe { ep::set_real::<M>(c, vr, nvr, value) }
            }
            /// FMI 2.0 `fmi2SetInteger`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2SetInteger`, as documented on [`ep::set_integer`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Integer,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2SetInteger`'s FMI contract, which is `ep::set_integer`'s.
                unsafe { ep::set_integer::<M>(c, vr, nvr, value) }
            }
            /// FMI 2.0 `fmi2SetBoolean`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2SetBoolean`, as documented on [`ep::set_boolean`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Boolean,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2SetBoolean`'s FMI contract, which is `ep::set_boolean`'s.
                unsafe { ep::set_boolean::<M>(c, vr, nvr, value) }
            }
            /// FMI 2.0 `fmi2SetString`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2SetString`, as documented on [`ep::set_string`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2String,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2SetString`'s FMI contract, which is `ep::set_string`'s.
                unsafe { ep::set_string::<M>(c, vr, nvr, value) }
            }
            /// FMI 2.0 `fmi2GetFMUstate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2GetFMUstate`, as documented on [`ep::get_fmu_state`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: Fmi2Component,
                fmu_state: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2GetFMUstate`'s FMI contract, which is `ep::get_fmu_state`'s.
                unsafe { ep::get_fmu_state::<M>(c, fmu_state) }
            }
            /// FMI 2.0 `fmi2SetFMUstate`.
            #[no_mangle]
            pub extern "C" fn fmi2SetFMUstate(
                c: Fmi2Component,
                fmu_state: Fmi2FmuState,
            ) -> Fmi2Status {
                ep::set_fmu_state::<M>(c, fmu_state)
            }
            /// FMI 2.0 `fmi2FreeFMUstate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2FreeFMUstate`, as documented on [`ep::free_fmu_state`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: Fmi2Component,
                fmu_state: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2FreeFMUstate`'s FMI contract, which is `ep::free_fmu_state`'s.
                unsafe { ep::free_fmu_state::<M>(c, fmu_state) }
            }
            /// FMI 2.0 `fmi2SerializedFMUstateSize`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2SerializedFMUstateSize`, as documented on [`ep::serialized_fmu_state_size`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                fmu_state: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2SerializedFMUstateSize`'s FMI contract, which is `ep::serialized_fmu_state_size`'s.
                unsafe { ep::serialized_fmu_state_size::<M>(c, fmu_state, size) }
            }
            /// FMI 2.0 `fmi2SerializeFMUstate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2SerializeFMUstate`, as documented on [`ep::serialize_fmu_state`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                fmu_state: Fmi2FmuState,
                serialized_state: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2SerializeFMUstate`'s FMI contract, which is `ep::serialize_fmu_state`'s.
                unsafe { ep::serialize_fmu_state::<M>(c, fmu_state, serialized_state, size) }
            }
            /// FMI 2.0 `fmi2DeSerializeFMUstate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2DeSerializeFMUstate`, as documented on [`ep::deserialize_fmu_state`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                serialized_state: *const Fmi2Byte,
                size: usize,
                fmu_state: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2DeSerializeFMUstate`'s FMI contract, which is `ep::deserialize_fmu_state`'s.
                unsafe { ep::deserialize_fmu_state::<M>(c, serialized_state, size, fmu_state) }
            }
            /// FMI 2.0 `fmi2GetDirectionalDerivative`.
            #[no_mangle]
            pub extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                _v_unknown_ref: *const Fmi2ValueReference,
                _n_unknown: usize,
                _v_known_ref: *const Fmi2ValueReference,
                _n_known: usize,
                _dv_known: *const Fmi2Real,
                _dv_unknown: *mut Fmi2Real,
            ) -> Fmi2Status {
                ep::get_directional_derivative::<M>(c)
            }
            /// FMI 2.0 `fmi2SetRealInputDerivatives`.
            #[no_mangle]
            pub extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _nvr: usize,
                _order: *const Fmi2Integer,
                _value: *const Fmi2Real,
            ) -> Fmi2Status {
                ep::set_real_input_derivatives::<M>(c)
            }
            /// FMI 2.0 `fmi2GetRealOutputDerivatives`.
            #[no_mangle]
            pub extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _nvr: usize,
                _order: *const Fmi2Integer,
                _value: *mut Fmi2Real,
            ) -> Fmi2Status {
                ep::get_real_output_derivatives::<M>(c)
            }
            /// FMI 2.0 `fmi2DoStep`.
            #[no_mangle]
            pub extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                current_communication_point: Fmi2Real,
                communication_step_size: Fmi2Real,
                no_set_fmu_state_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                ep::do_step::<M>(
                    c,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior,
                )
            }
            /// FMI 2.0 `fmi2CancelStep`.
            #[no_mangle]
            pub extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                ep::cancel_step::<M>(c)
            }
            /// FMI 2.0 `fmi2GetStatus`.
            #[no_mangle]
            pub extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2Status,
            ) -> Fmi2Status {
                ep::get_status::<M>(c, kind, value)
            }
            /// FMI 2.0 `fmi2GetRealStatus`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2GetRealStatus`, as documented on [`ep::get_real_status`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2Real,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2GetRealStatus`'s FMI contract, which is `ep::get_real_status`'s.
                unsafe { ep::get_real_status::<M>(c, kind, value) }
            }
            /// FMI 2.0 `fmi2GetIntegerStatus`.
            #[no_mangle]
            pub extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2Integer,
            ) -> Fmi2Status {
                ep::get_integer_status::<M>(c, kind, value)
            }
            /// FMI 2.0 `fmi2GetBooleanStatus`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of `fmi2GetBooleanStatus`, as documented on [`ep::get_boolean_status`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                // SAFETY: the caller upholds `fmi2GetBooleanStatus`'s FMI contract, which is `ep::get_boolean_status`'s.
                unsafe { ep::get_boolean_status::<M>(c, kind, value) }
            }
            /// FMI 2.0 `fmi2GetStringStatus`.
            #[no_mangle]
            pub extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2String,
            ) -> Fmi2Status {
                ep::get_string_status::<M>(c, kind, value)
            }
        }
    };
}

/// Names of the 34 FMI 2.0 Co-Simulation functions every FMU of this layer exports.
pub const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
