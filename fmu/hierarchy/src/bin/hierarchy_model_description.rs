//! Prints the multi-task controller FMU's modelDescription.xml (`xml`, default),
//! documentation (`html`) or model identifier (`identifier`), from the same table the
//! binary uses.

fn main() -> std::process::ExitCode {
    fmu::description_tool::run::<fmu_hierarchy::HierarchyModel>("hierarchy-model-description")
}
