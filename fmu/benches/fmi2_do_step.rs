//! Benchmark of one communication step through the C ABI: fmi2SetReal of every Real input,
//! fmi2DoStep(1 ms), fmi2GetReal of every Real output.
//!
//! The FMU is `FMU_BENCH_FMU` (default build/fmus/arm7/arm7_plant.fmu; point it at
//! `arm7_controller.fmu` for the controller figure). Run:
//! `cargo bench -p fmu --bench fmi2_do_step`.

use criterion::{criterion_group, criterion_main, Criterion};
use fmu::fmi2_types::{Fmi2Status, FMI2_TRUE};
use fmu_conformance::{parse_model_description, FmuLibrary, TestInstance};
use std::io::Read;
use std::path::PathBuf;

/// GUID, Real input and Real output value references from modelDescription.xml (the one
/// reader of the tests, `fmu_conformance::parse_model_description`).
fn guid_and_real_io(xml: &str) -> (String, Vec<u32>, Vec<u32>) {
    let (guid, variables) = parse_model_description(xml).expect("a valid modelDescription.xml");
    let real_vrs = |causality: &str| -> Vec<u32> {
        variables
            .iter()
            .filter(|v| v.type_name == "Real" && v.causality == causality)
            .map(|v| v.value_reference)
            .collect()
    };
    (guid, real_vrs("input"), real_vrs("output"))
}

fn bench_step(c: &mut Criterion) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let fmu_path = std::env::var("FMU_BENCH_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|_| root.join("build/fmus/arm7/arm7_plant.fmu"));
    let Ok(file) = std::fs::File::open(&fmu_path) else {
        eprintln!("fmi2_do_step: {} not found; build it with `cargo run --release -p fmu-packaging --bin build-fmus`", fmu_path.display());
        return;
    };
    let mut archive = zip::ZipArchive::new(file).expect("an FMU is a zip archive");
    let mut xml = String::new();
    archive
        .by_name("modelDescription.xml")
        .expect("modelDescription.xml")
        .read_to_string(&mut xml)
        .expect("UTF-8 XML");
    let (guid, inputs, outputs) = guid_and_real_io(&xml);
    let binary = (0..archive.len())
        .find_map(|i| {
            archive
                .by_index(i)
                .ok()
                .and_then(|f| f.name().ok().map(|n| n.into_owned()))
                .filter(|n| n.starts_with("binaries/linux64/"))
        })
        .expect("a linux64 binary");
    let dir = std::env::temp_dir().join(format!("fmi2_bench_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let so_path = dir.join("fmu.so");
    let mut so = Vec::new();
    archive
        .by_name(&binary)
        .expect("binary")
        .read_to_end(&mut so)
        .expect("read binary");
    std::fs::write(&so_path, so).expect("write binary");

    let library = FmuLibrary::load(&so_path).expect("load FMU binary");
    let instance = TestInstance::new(&library, "bench", &guid).expect("instantiate");
    instance.initialize(&[]).expect("initialize");
    let input_values = vec![0.0; inputs.len()];
    let mut output_values = vec![0.0; outputs.len()];
    let mut time = 0.0;
    let step = 0.001;
    let name = format!(
        "set {} inputs + fmi2DoStep(1 ms) + get {} outputs: {}",
        inputs.len(),
        outputs.len(),
        fmu_path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    );
    c.bench_function(&name, |b| {
        b.iter(|| {
            // SAFETY: live instance; arrays sized by the value-reference lists.
            unsafe {
                let api = &instance.api;
                let s1 = (api.set_real)(
                    instance.component,
                    inputs.as_ptr(),
                    inputs.len(),
                    input_values.as_ptr(),
                );
                let s2 = (api.do_step)(instance.component, time, step, FMI2_TRUE);
                let s3 = (api.get_real)(
                    instance.component,
                    outputs.as_ptr(),
                    outputs.len(),
                    output_values.as_mut_ptr(),
                );
                assert!(
                    s1 == Fmi2Status::Ok && s2 == Fmi2Status::Ok && s3 == Fmi2Status::Ok,
                    "FMU call failed: {:?}",
                    instance.sink.records()
                );
            }
            time += step;
            std::hint::black_box(&output_values);
        })
    });
    drop(instance);
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
