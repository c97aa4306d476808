//! Builds the RailWagon cdylib and packs `target/fmu/RailWagon.fmu`:
//! modelDescription.xml (generated from the variable table), binaries/linux64/RailWagon.so,
//! resources/ and documentation/index.html.
//!
//! ```text
//! cargo run --release -p fmu-pack                              # build (release) and pack
//! cargo run -p fmu-pack -- --profile dev                       # pack the dev build (faster)
//! cargo run -p fmu-pack -- --write-model-description           # refresh modelDescription/
//! ```

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

mod documentation;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

fn workspace_root() -> PathBuf {
    // fmu-pack/ lives directly in the workspace root.
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

/// Every file below `dir`, sorted, as paths relative to `dir`.
fn files_below(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        for entry in fs::read_dir(dir.join(&rel))? {
            let entry = entry?;
            let path = rel.join(entry.file_name());
            if entry.file_type()?.is_dir() {
                stack.push(path);
            } else {
                out.push(path);
            }
        }
    }
    out.sort();
    Ok(out)
}

fn pack(root: &Path, profile: &str) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .current_dir(root)
        .args(["build", "--lib", "-p", "railwagon", "--profile", profile])
        .status()
        .map_err(|e| format!("cannot run {cargo}: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build --profile {profile} failed: {status}"));
    }
    let target = target_dir(root);
    let profile_dir = if profile == "dev" { "debug" } else { profile };
    let so = target.join(profile_dir).join("librailwagon.so");
    let binary = fs::read(&so).map_err(|e| format!("{}: {e}", so.display()))?;

    let out_dir = target.join("fmu");
    fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let fmu = out_dir.join(format!("{}.fmu", railwagon::fmi2::MODEL_IDENTIFIER));
    let file = fs::File::create(&fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let mut add = |name: &str, data: &[u8]| -> Result<(), String> {
        zip.start_file(name, options)
            .and_then(|_| zip.write_all(data).map_err(Into::into))
            .map_err(|e| format!("{}: {name}: {e}", fmu.display()))
    };
    add(
        "modelDescription.xml",
        railwagon::fmi2::model_description().as_bytes(),
    )?;
    add(
        &format!("binaries/linux64/{}.so", railwagon::fmi2::MODEL_IDENTIFIER),
        &binary,
    )?;
    for dir in ["resources", "documentation"] {
        let base = root.join(dir);
        let files = files_below(&base).map_err(|e| format!("{}: {e}", base.display()))?;
        for rel in files {
            let mut data =
                fs::read(base.join(&rel)).map_err(|e| format!("{}: {e}", rel.display()))?;
            if dir == "documentation" && rel == Path::new("index.html") {
                // The variable tables come from the variable table, like the XML.
                let template = String::from_utf8(data).map_err(|e| format!("index.html: {e}"))?;
                data = documentation::page(&template)?.into_bytes();
            }
            add(&format!("{dir}/{}", rel.to_string_lossy()), &data)?;
        }
    }
    zip.finish()
        .map_err(|e| format!("{}: {e}", fmu.display()))?;
    // The C header, next to the FMU, for C importers.
    let header = target.join("include").join("RailWagon.h");
    if header.is_file() {
        let _ = fs::copy(&header, out_dir.join("RailWagon.h"));
    }
    Ok(fmu)
}

fn main() -> ExitCode {
    let root = workspace_root();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut profile = "release".to_owned();
    let mut write_md = false;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--write-model-description" => write_md = true,
            "--profile" if i + 1 < args.len() => {
                profile = args[i + 1].clone();
                i += 1;
            }
            other => {
                eprintln!(
                    "fmu-pack: unknown argument {other}\nusage: fmu-pack [--profile dev|release] [--write-model-description]"
                );
                return ExitCode::from(2);
            }
        }
        i += 1;
    }
    if write_md {
        let path = root.join("modelDescription").join("modelDescription.xml");
        let result = fs::create_dir_all(root.join("modelDescription"))
            .and_then(|_| fs::write(&path, railwagon::fmi2::model_description()));
        return match result {
            Ok(()) => {
                println!("wrote {}", path.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("fmu-pack: {}: {e}", path.display());
                ExitCode::FAILURE
            }
        };
    }
    match pack(&root, &profile) {
        Ok(fmu) => {
            println!(
                "packed {} (GUID {})",
                fmu.display(),
                railwagon::fmi2::guid()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmu-pack: {e}");
            ExitCode::FAILURE
        }
    }
}
