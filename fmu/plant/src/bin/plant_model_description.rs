//! Prints the plant FMU's modelDescription.xml (`xml`, default) or documentation (`html`),
//! from the same table the binary uses (run by the `build-fmus` packager).

use fmu::FmuModel;
use fmu_plant::PlantModel;
use std::process::ExitCode;

fn main() -> ExitCode {
    let what = std::env::args().nth(1).unwrap_or_else(|| "xml".to_owned());
    let (info, table) = (PlantModel::info(), PlantModel::variables());
    match what.as_str() {
        "xml" => match fmu::model_description::model_description_xml(info, table) {
            Ok(xml) => print!("{xml}"),
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        },
        "html" => print!("{}", fmu::documentation::documentation_html(info, table)),
        "identifier" => println!("{}", info.model_identifier),
        other => {
            eprintln!("usage: plant-model-description [xml|html|identifier] (got {other:?})");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
