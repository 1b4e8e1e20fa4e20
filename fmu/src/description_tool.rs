//! The `<kind>-model-description` binary of every FMU crate, in one call: prints the
//! modelDescription.xml (`xml`, default), the HTML documentation (`html`) or the model
//! identifier (`identifier`) from the same table the binary dispatches on. The
//! `build-fmus` packager runs it.

use std::process::ExitCode;

use crate::FmuModel;

/// Runs the tool for model `M` with the process arguments; `program` names it in usage.
pub fn run<M: FmuModel>(program: &str) -> ExitCode {
    let what = std::env::args().nth(1).unwrap_or_else(|| "xml".to_owned());
    let (info, table) = (M::info(), M::variables());
    match what.as_str() {
        "xml" => match crate::model_description::model_description_xml(info, table) {
            Ok(xml) => print!("{xml}"),
            Err(e) => {
                eprintln!("{program}: {e}");
                return ExitCode::FAILURE;
            }
        },
        "html" => print!("{}", crate::documentation::documentation_html(info, table)),
        "identifier" => println!("{}", info.model_identifier),
        other => {
            eprintln!("usage: {program} [xml|html|identifier] (got {other:?})");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
