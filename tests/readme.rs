//! The README's walk-through scenario is the shipped file, so that what a newcomer reads is
//! what runs.

#[test]
fn the_readme_walk_through_is_scenarios_first_ron() {
    let readme = std::fs::read_to_string("README.md").unwrap();
    let start = readme.find("```ron\nScenario(").expect("the README shows a scenario") + "```ron\n".len();
    let block = &readme[start..start + readme[start..].find("```").unwrap()];
    let file = std::fs::read_to_string("scenarios/first.ron").unwrap();
    assert!(file.ends_with(block), "scenarios/first.ron differs from the README's block:\n{block}");
    flexdem::Scene::load(std::path::Path::new("scenarios/first.ron")).unwrap_or_else(|e| panic!("{e}"));
}
