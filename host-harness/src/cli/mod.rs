//! Command-line interface of `tsd`. Option names are the model's vocabulary: a `Params` field
//! with underscores turned into dashes (`--crack-position`), which is also the FMI parameter
//! name with dashes turned back into underscores.
//!
//! Parsing checks only the *form* of a value (a number, one of the listed words); the allowed
//! *range* of every model parameter is checked by the model itself (`Params::validate`), so
//! the ranges are written once, in fmu/src/model. The model options' `--help` ends each
//! option with its default and range, read from `Params::default()` and `fmu::model::ranges`
//! ([`command`]). Numeric options accept values starting with `-` (`--speed -5` is the
//! same as `--speed=-5`: a negative value reaches the range check and gets its message).

//!
//! Files: `args.rs` (the commands and their options), `values.rs` (the value parsers: form
//! only, the accepted form in the message); here the command with the model notes, and how
//! an error is printed.

mod args;
mod values;

pub use args::*;
pub use values::{F64List, SensorsList, SnrList, TrackChoice};

use clap::{Args, CommandFactory, FromArgMatches};
use fmu::model::{ranges, readable, Integrator, Params, RoadClass, RoadKind, SensorLayout};
use studies::detectability::Settings;

/// `tsd`'s command line: [`Cli`] with each model option's help ending in its default and the
/// values it allows, both read from the model ([`model_note`]).
pub fn command() -> clap::Command {
    let ids: Vec<String> = ModelArgs::augment_args(clap::Command::new("model"))
        .get_arguments()
        .map(|a| a.get_id().to_string())
        .collect();
    let mut cmd = Cli::command();
    for sub in ["simulate", "cosim", "ssp"] {
        cmd = cmd.mut_subcommand(sub, |mut c| {
            for id in &ids {
                c = c.mut_arg(id, |a| {
                    let help = a.get_help().map(ToString::to_string).unwrap_or_default();
                    a.help(format!("{help}. {}", model_note(id)))
                });
            }
            c
        });
    }
    // The detection-limit study's grid: its defaults from its own settings.
    let (full, quick) = (Settings::full(), Settings::quick());
    let list = |v: &[f64]| v.iter().map(|&x| readable(x)).collect::<Vec<_>>().join(",");
    let defaults = [
        ("runs", full.runs.to_string(), quick.runs.to_string()),
        ("damage", list(&full.damage), list(&quick.damage)),
        ("noise_std", list(&full.noise_std), list(&quick.noise_std)),
        ("speeds", list(&full.speeds), list(&quick.speeds)),
        (
            "crack_positions",
            list(&full.crack_positions),
            list(&quick.crack_positions),
        ),
        (
            "youngs_sigma",
            list(&full.youngs_sigma),
            list(&quick.youngs_sigma),
        ),
    ];
    // The paper study's run counts from its settings.
    let cmd = cmd.mut_subcommand("paper", |mut c| {
        for (id, (full, quick)) in [
            ("runs", studies::paper::RUNS),
            ("mc_runs", studies::paper::MC_RUNS),
        ] {
            c = c.mut_arg(id, |a| {
                let help = a.get_help().map(ToString::to_string).unwrap_or_default();
                a.help(format!("{help}. Default: {full} ({quick} with --quick)."))
            });
        }
        c.mut_arg("noise_std", |a| {
            let help = a.get_help().map(ToString::to_string).unwrap_or_default();
            a.help(format!(
                "{help}. Default: {}.",
                readable(studies::paper::PAPER_NOISE_STD_M)
            ))
        })
    });
    cmd.mut_subcommand("detectability", |mut c| {
        for (id, full, quick) in defaults {
            c = c.mut_arg(id, |a| {
                let help = a.get_help().map(ToString::to_string).unwrap_or_default();
                let quick = if quick == full {
                    String::new()
                } else {
                    format!(" ({quick} with --quick)")
                };
                a.help(format!("{help}. Default: {full}{quick}."))
            });
        }
        c
    })
}

/// Parses `tsd`'s arguments (the first is the program name) with [`command`].
pub fn parse_from<I, T>(args: I) -> Result<Cli, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let matches = command().try_get_matches_from(args)?;
    Cli::from_arg_matches(&matches)
}

/// "Default: 13.5. Allowed: [0, span = 20]." for the model option of the `Params` field (=
/// FMI parameter) `field`: the default is the paper scenario's (`Params::default()`, as the
/// FMU's start value), the allowed values the range `Params::validate` checks.
pub fn model_note(field: &str) -> String {
    let p = Params::default();
    let default = match field {
        "snr" | "noise_std" => "none (no noise)".to_owned(),
        _ => fmu::fmi::parameter_values(&p)
            .into_iter()
            .find(|(name, _)| *name == field)
            .map(|(_, v)| match v {
                harness_core::coupling::ParamValue::Real(v) => readable(v),
                harness_core::coupling::ParamValue::Integer(i) => i.to_string(),
                harness_core::coupling::ParamValue::String(s) => s,
            })
            .unwrap_or_default(),
    };
    let allowed = match field {
        "crack_position" => format!(
            "[{}, span] (span = {} m)",
            readable(ranges::CRACK_POSITION.lo),
            readable(p.span)
        ),
        "road_class" => RoadClass::NAMES
            .iter()
            .filter_map(|n| RoadClass::from_name(n))
            .map(|c| format!("{} ({} m^3)", c.name(), readable(c.gd_n0())))
            .collect::<Vec<_>>()
            .join(", "),
        "sensors" => [SensorLayout::Three, SensorLayout::Five]
            .iter()
            .map(|l| {
                let at: Vec<String> = l.offsets().iter().map(|&o| readable(o)).collect();
                format!("{} (at {} m)", l.count(), at.join(", "))
            })
            .collect::<Vec<_>>()
            .join(" or "),
        "track" => "-1 or a track index >= 0".to_owned(),
        "road" => RoadKind::SPELLINGS.to_owned(),
        "integrator" => Integrator::NAMES.join(" or "),
        _ => ranges::of(field).map_or_else(String::new, |r| r.interval()),
    };
    format!("Default: {default}. Allowed: {allowed}.")
}

/// Renders a clap error as the one line the team standard asks for (clap's own rendering adds
/// usage and tips on further lines).
/// The option of a settings field, the one place a field becomes command-line text:
/// `crack_position` → `--crack-position`.
///
/// ```
/// assert_eq!(host_harness::cli::option_of("crack_position"), "--crack-position");
/// ```
pub fn option_of(field: &str) -> String {
    format!("--{}", field.replace('_', "-"))
}

/// An error of the libraries as `tsd` prints it: each field named as its option.
///
/// ```
/// use harness_core::HarnessError;
/// let e = HarnessError::field("damage", " 1.5: must be in [0, 1)");
/// assert_eq!(host_harness::cli::error_line(&e), "--damage 1.5: must be in [0, 1)");
/// ```
pub fn error_line(e: &harness_core::HarnessError) -> String {
    e.render(&option_of)
}

pub fn one_line(err: &clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue};
    let rendered = err.render().to_string();
    let mut lines = rendered.lines().skip_while(|l| l.trim().is_empty());
    let mut line = lines
        .next()
        .unwrap_or("error: invalid command line")
        .trim()
        .to_owned();
    // "the following required arguments were not provided:" lists them on the next lines.
    if line.ends_with(':') {
        let listed: Vec<&str> = lines
            .take_while(|l| !l.trim().is_empty())
            .map(str::trim)
            .collect();
        line.push(' ');
        line.push_str(&listed.join(", "));
    }
    if let Some(ContextValue::Strings(valid)) = err.get(ContextKind::ValidValue) {
        line.push_str(&format!(" (allowed: {})", valid.join(", ")));
    }
    if let Some(ContextValue::String(s)) = err.get(ContextKind::SuggestedArg) {
        line.push_str(&format!(" (did you mean {s}?)"));
    }
    line
}

#[cfg(test)]
mod tests {
    use super::option_of as option_name;
    use super::values::*;
    use super::*;
    use fmu::model::Noise;
    use harness_core::campaign::Shard;

    fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
        parse_from(std::iter::once("tsd").chain(args.iter().copied()))
    }

    #[test]
    fn options_map_onto_params() {
        let cli = parse(&[
            "simulate",
            "--damage",
            "0.3",
            "--road",
            "file:/tmp/p.csv",
            "--sensors",
            "3",
            "--track",
            "-1",
            "--snr",
            "75",
            "--integrator",
            "newmark",
            "--crack-position",
            "10",
        ])
        .unwrap();
        let Command::Simulate(a) = cli.command else {
            panic!("not simulate")
        };
        let p = a.model.apply(&Params::default());
        assert_eq!(p.damage, 0.3);
        assert_eq!(p.crack_position, 10.0);
        assert_eq!(p.road, RoadKind::File("/tmp/p.csv".into()));
        assert_eq!(p.sensors, SensorLayout::Three);
        assert_eq!(p.track, None);
        assert_eq!(p.noise, Noise::SnrDb(75.0));
        assert_eq!(p.integrator, Integrator::Newmark);
        // untouched fields keep the paper scenario
        assert_eq!(p.speed, Params::default().speed);
    }

    #[test]
    fn bad_values_give_one_line_naming_the_option() {
        for (args, needle) in [
            (vec!["simulate", "--sensors", "4"], "expected 3 or 5"),
            (vec!["simulate", "--damage", "abc"], "--damage"),
            (
                vec!["simulate", "--road", "gravel"],
                "smooth, iso or file:PATH",
            ),
            (
                vec!["simulate", "--snr", "75", "--noise-std", "1e-6"],
                "--noise-std",
            ),
            (vec!["campaign", "--shard", "0/4"], "K/N"),
            (vec!["simulate", "--dampage", "0.1"], "--dampage"),
            (vec!["paper"], "--out <DIR>"),
            (vec!["simulate", "--filter", "f32"], "--processed"),
        ] {
            let e = parse(&args).unwrap_err();
            let line = one_line(&e);
            assert!(!line.contains('\n'));
            assert!(line.contains(needle), "{args:?}: {line}");
            assert_eq!(e.exit_code(), 2);
        }
    }

    /// Every option whose value is a number (or a list of numbers, K/N, 3|5) takes a value
    /// starting with `-` as its value, as `--x=-5` does: the value's own check answers, never
    /// clap's "unexpected argument".
    #[test]
    fn every_numeric_option_takes_a_negative_value() {
        let not_numbers = [
            "PATH", "DIR", "FILE", "CSV", "REC.csv", "KIND", "CLASS", "NAME",
        ];
        let mut checked = 0;
        for sub in command().get_subcommands() {
            for arg in sub.get_arguments() {
                let (Some(long), Some(names)) = (arg.get_long(), arg.get_value_names()) else {
                    continue;
                };
                if !arg.get_action().takes_values()
                    || not_numbers.contains(&names[0].as_str())
                    || names[0] == "q31|f32"
                {
                    continue;
                }
                for value in ["-5", "-1e-5", "-0.5,2"] {
                    let spaced = parse(&[sub.get_name(), &format!("--{long}"), value]);
                    if let Err(e) = &spaced {
                        assert_ne!(
                            e.kind(),
                            clap::error::ErrorKind::UnknownArgument,
                            "{} --{long} {value}: {}",
                            sub.get_name(),
                            one_line(e)
                        );
                    }
                    let joined = parse(&[sub.get_name(), &format!("--{long}={value}")]);
                    assert_eq!(
                        spaced.map_err(|e| one_line(&e)).err(),
                        joined.map_err(|e| one_line(&e)).err(),
                        "{} --{long} {value}",
                        sub.get_name()
                    );
                }
                checked += 1;
            }
        }
        assert!(checked > 50, "{checked}");
    }

    /// A negative count or seed of the model gets the model's range, not the type's.
    #[test]
    fn negative_model_integers_get_the_models_range() {
        for (args, needle) in [
            (["simulate", "--elements", "-3"], "must be in [1, 1000]"),
            (["simulate", "--seed", "-1"], "must be in [0, 2147483647]"),
            (["cosim", "--road-seed", "-1"], "must be in [0, 2147483647]"),
        ] {
            let line = one_line(&parse(&args).unwrap_err());
            assert!(
                line.contains(needle) && line.contains("'-"),
                "{args:?}: {line}"
            );
        }
    }

    /// The model options' help ends with the default and the range of the one range table.
    #[test]
    fn model_help_shows_the_models_default_and_range() {
        let mut cmd = command();
        let help = cmd
            .find_subcommand_mut("simulate")
            .unwrap()
            .render_help()
            .to_string();
        let p = Params::default();
        for (field, default) in [
            ("damage", p.damage),
            ("speed", p.speed),
            ("dt", p.dt),
            ("tyre_patch", p.tyre_patch),
            ("sensor_resolution", p.sensor_resolution),
            ("approach_length", p.approach_length),
        ] {
            let r = ranges::of(field).unwrap();
            let note = format!("Default: {}. Allowed: {}.", readable(default), r.interval());
            assert_eq!(model_note(field), note);
            let flat = help.split_whitespace().collect::<Vec<_>>().join(" ");
            assert!(flat.contains(&note), "{field}: {note} not in the help");
        }
        assert_eq!(model_note("dt"), "Default: 0.001. Allowed: [1e-6, 0.1].");
        assert_eq!(
            model_note("snr"),
            "Default: none (no noise). Allowed: [1, 300]."
        );
        assert!(model_note("sensors").contains("5 (at 2, 1, 0, -1, -2 m)"));
        // Every model option carries a note, in every command that has the model options.
        for sub in ["simulate", "cosim", "ssp"] {
            let c = cmd.find_subcommand_mut(sub).unwrap();
            for id in ["damage", "road", "elements", "track", "noise_std"] {
                let arg = c.get_arguments().find(|a| a.get_id() == id).unwrap();
                let h = arg.get_help().unwrap().to_string();
                assert!(
                    h.contains("Default: ") && h.contains("Allowed: "),
                    "{sub} {id}: {h}"
                );
            }
        }
    }

    #[test]
    fn shard_and_lists_parse() {
        assert_eq!(parse_shard("3/8"), Ok(Shard { index: 3, count: 8 }));
        assert!(parse_shard("9/8").is_err());
        assert_eq!(
            parse_snr_list("75, none").unwrap().0,
            vec![Some(75.0), None]
        );
        assert_eq!(option_name("crack_position"), "--crack-position");
    }
}
