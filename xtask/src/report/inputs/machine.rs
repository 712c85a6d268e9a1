//! The machine and the toolchain the report describes: /proc/cpuinfo and `rustc --version`,
//! read when the report is written.

/// The machine the report describes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Machine {
    /// CPU model (`model name` in /proc/cpuinfo).
    pub cpu: String,
    /// Logical CPUs (`processor` entries in /proc/cpuinfo).
    pub logical_cpus: usize,
    /// Operating system and architecture (`linux x86_64`).
    pub os: String,
}
/// The CPU model and the number of logical CPUs from the text of /proc/cpuinfo
/// (`None` for a field it does not have).
pub fn parse_cpuinfo(text: &str) -> (Option<String>, Option<usize>) {
    let field = |line: &str, key: &str| {
        let (k, v) = line.split_once(':')?;
        (k.trim() == key).then(|| v.trim().to_string())
    };
    let model = text.lines().find_map(|l| field(l, "model name"));
    let processors = text
        .lines()
        .filter(|l| field(l, "processor").is_some())
        .count();
    (model, (processors > 0).then_some(processors))
}
/// The machine this runs on: /proc/cpuinfo where there is one.
pub fn read_machine() -> Machine {
    let (cpu, cpus) = std::fs::read_to_string("/proc/cpuinfo")
        .map(|text| parse_cpuinfo(&text))
        .unwrap_or((None, None));
    Machine {
        cpu: cpu.unwrap_or_else(|| "unknown CPU".into()),
        logical_cpus: cpus
            .or_else(|| std::thread::available_parallelism().ok().map(|n| n.get()))
            .unwrap_or(1),
        os: format!("{} {}", std::env::consts::OS, std::env::consts::ARCH),
    }
}
/// `rustc --version` of `$RUSTC` or of the `rustc` on the path.
pub fn read_rustc_version() -> String {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    std::process::Command::new(rustc)
        .arg("--version")
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "rustc (version unknown: `rustc --version` failed)".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpuinfo_gives_model_and_processor_count() {
        let text = "processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 7B13\n\n\
                    processor\t: 1\nmodel name\t: AMD EPYC 7B13\n";
        assert_eq!(parse_cpuinfo(text), (Some("AMD EPYC 7B13".into()), Some(2)));
        assert_eq!(parse_cpuinfo(""), (None, None));
    }
}
