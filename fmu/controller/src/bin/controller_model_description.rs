//! Prints the controller FMU's modelDescription.xml (`xml`, default), its documentation
//! (`html`) or its model identifier (`identifier`), from the same table the binary uses
//! (run by the `build-fmus` packager).

use fmu::FmuModel;
use fmu_controller::ControllerModel;
use std::process::ExitCode;

fn main() -> ExitCode {
    let what = std::env::args().nth(1).unwrap_or_else(|| "xml".to_owned());
    let (info, table) = (ControllerModel::info(), ControllerModel::variables());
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
            eprintln!("usage: controller-model-description [xml|html|identifier] (got {other:?})");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
