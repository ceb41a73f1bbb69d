//! `aquamilr keys`: every scenario key with its default, allowed values and doc comment, as a
//! plain listing or as the Markdown page `docs/scenario-keys.md`.

use clap::Args;

use aquamilr_keys::KeyInfo;

/// Arguments of `aquamilr keys`.
#[derive(Args)]
pub struct KeysArgs {
    /// Print the Markdown reference (docs/scenario-keys.md) instead of the plain listing.
    #[arg(long)]
    markdown: bool,
}

/// The title and opening of `docs/scenario-keys.md`; the tables follow from the catalogue.
const REFERENCE_INTRO: &str = "\
# Scenario keys

Every key of a scenario, with its default, allowed values, unit and doc comment, generated from
the code's own declarations. Do not edit this page: regenerate it with
`cargo run --release -- keys --markdown > docs/scenario-keys.md` (the test `scenario_keys_doc`
fails while it is stale).

A scenario file is a JSON object with one object per section below:
`{\"gait\": {\"temporal_freq_hz\": 0.1}, \"compliance\": {\"feedback\": true}}`. Every key is
optional and takes its default; an unknown key is refused, naming it. The same dotted keys are
what `--set KEY=VALUE` (`aquamilr run`, `aquamilr validate`), a sweep's `set` and `grid`
([sweeps.md](sweeps.md)) and a calibration's `free` ([calibration.md](calibration.md)) name;
`compliance.g[2]` is one element of a list. A scenario is validated once, when it is loaded: an
error names the key and its allowed values, and the command exits with code 2.

*default* is the value as JSON; *allowed* the interval of allowed values (`(0, 5]` is above 0
and at most 5; `>= 0` has no upper end) with the unit, or the unit alone where the key's rule
is not an interval (the description says it); *calibration may free it* says whether
`aquamilr calibrate` may fit the key, or why not. The physics behind the defaults, and their
sources, are in [model.md](model.md).";

/// The page `docs/scenario-keys.md`.
fn reference() -> String {
    aquamilr_keys::key_reference(REFERENCE_INTRO, aquamilr_sim::keys::scenario_keys())
}

/// One line per key: key, default, allowed values, whether calibration may free it, doc.
fn listing(keys: &[KeyInfo]) -> String {
    let width = keys.iter().map(|info| info.key.to_string().len()).max().unwrap_or(0);
    let mut out = String::new();
    for info in keys {
        let default = info.default.as_ref().map_or_else(|| "(none)".to_string(), ToString::to_string);
        let allowed = info.allowed().map(|range| format!("  {range}")).unwrap_or_default();
        let free = if info.freeable() { "  [free]" } else { "" };
        let description = info.description.split_whitespace().collect::<Vec<_>>().join(" ");
        let key = info.key.to_string();
        out.push_str(&format!("{key:<width$}  = {default}{allowed}{free}\n{:width$}    {description}\n", ""));
    }
    out
}

/// Runs `aquamilr keys`.
pub fn run(args: KeysArgs) -> anyhow::Result<()> {
    if args.markdown {
        print!("{}", reference());
    } else {
        print!("{}", listing(aquamilr_sim::keys::scenario_keys()));
    }
    Ok(())
}
