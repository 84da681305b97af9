//! The figures' TrueType font: `TSD_FONT=PATH` if set, else DejaVu Sans / Liberation Sans
//! from the usual places, else the first `.ttf` under /usr/share/fonts.

use plotters::style::{register_font, FontStyle};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The family name the font is registered under.
pub(super) const FONT_FAMILY: &str = "sans-serif";

fn font_candidates() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = Vec::new();
    if let Some(p) = std::env::var_os("TSD_FONT") {
        v.push(p.into());
    }
    for p in [
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/TTF/DejaVuSans.ttf",
        "/usr/share/fonts/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
        "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
        "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
        "/Library/Fonts/Arial.ttf",
        "/System/Library/Fonts/Supplemental/Arial.ttf",
    ] {
        v.push(p.into());
    }
    fn walk(dir: &Path, out: &mut Vec<PathBuf>, depth: usize) {
        if depth > 4 {
            return;
        }
        if let Ok(rd) = std::fs::read_dir(dir) {
            let mut entries: Vec<_> = rd.flatten().map(|e| e.path()).collect();
            entries.sort();
            for p in entries {
                if p.is_dir() {
                    walk(&p, out, depth + 1);
                } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("ttf")) {
                    out.push(p);
                }
            }
        }
    }
    walk(Path::new("/usr/share/fonts"), &mut v, 0);
    v
}

/// Registers a TrueType font with plotters once per process.
pub fn ensure_font() -> Result<(), String> {
    static FONT: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    FONT.get_or_init(|| {
        for path in font_candidates() {
            let Ok(bytes) = std::fs::read(&path) else {
                continue;
            };
            // plotters keeps a &'static reference; the font lives for the whole process.
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            if register_font(FONT_FAMILY, FontStyle::Normal, bytes).is_ok() {
                return Ok(path);
            }
        }
        Err(
            "no TrueType font found for the figures: install fonts-dejavu-core or set \
             TSD_FONT=/path/to/font.ttf"
                .to_owned(),
        )
    })
    .as_ref()
    .map(|_| ())
    .map_err(Clone::clone)
}
