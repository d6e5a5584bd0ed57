//! `--range MIN,MAX` and `--clip PERCENT` for every command that bakes values into a GLB or
//! draws them (`meridian render`), and the line (or JSON) that names the colour map and the
//! value range used. The colours come
//! from the one colour map of the workspace, `mesh_core::io::colormap`.

use meridian_mesh_core::io::colormap::{Baked, ColorMap, ColorRange};

use crate::error::{CliError, CliResult};

/// The colour-range flags (flattened into a command's arguments).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct ColorArgs {
    /// Values mapped to the two ends of the colour map (a `.glb` output, a render): `MIN,MAX`.
    #[arg(long, value_name = "MIN,MAX", allow_hyphen_values = true, conflicts_with = "clip")]
    pub range: Option<String>,
    /// Percent of the values cut from each end to choose the colour range (a `.glb` output, a
    /// render; default 1: the 1st to 99th percentile; 0 for the full min..max).
    #[arg(long, value_name = "PERCENT")]
    pub clip: Option<f64>,
}

impl ColorArgs {
    /// The range the flags ask for.
    ///
    /// # Errors
    /// [`CliError::Usage`] for a malformed `--range` or a `--clip` outside `[0, 50)`.
    pub fn range(&self) -> CliResult<ColorRange> {
        if let Some(s) = &self.range {
            let [lo, hi] = crate::matrix::numbers::<2>("--range", s)?;
            if lo >= hi {
                return Err(CliError::Usage(format!("--range {s}: MIN must be below MAX")));
            }
            return Ok(ColorRange::Fixed(lo, hi));
        }
        match self.clip {
            None => Ok(ColorRange::default()),
            Some(p) if (0.0..50.0).contains(&p) => Ok(ColorRange::Clip(p)),
            Some(p) => Err(CliError::Usage(format!(
                "--clip {p}: give a percentage in [0, 50) cut from each end"
            ))),
        }
    }
}

/// What a GLB's colours mean, for summaries: the map, the column, the range and how it was
/// chosen, and the values beyond it.
pub fn describe(column: &str, range: ColorRange, baked: &Baked) -> (String, serde_json::Value) {
    describe_map(ColorMap::Viridis, column, range, baked.range, (baked.below, baked.above))
}

/// [`describe`] for any map, from the range used (`None` without finite values) and the counts
/// of values below and above it.
pub fn describe_map(
    map: ColorMap,
    column: &str,
    range: ColorRange,
    used: Option<(f64, f64)>,
    (below, above): (usize, usize),
) -> (String, serde_json::Value) {
    let how = match range {
        ColorRange::Full => "full range".to_string(),
        ColorRange::Clip(p) => format!("percentiles {p} to {}", 100.0 - p),
        ColorRange::Fixed(..) => "--range".to_string(),
    };
    let how = match map {
        ColorMap::Diverging => format!("{how}, symmetric about 0"),
        ColorMap::Viridis => how,
    };
    let name = map.name();
    let (lo, hi) = used.map_or((None, None), |(a, b)| (Some(a), Some(b)));
    let line = match used {
        Some((a, b)) => format!(
            "colour map {name}: `{column}` from {a:.6e} to {b:.6e} ({how}); {below} values below and {above} above drawn in the end colours"
        ),
        None => format!("colour map {name}: `{column}` has no finite value (all grey)"),
    };
    let json = serde_json::json!({
        "name": name,
        "column": column,
        "min": lo,
        "max": hi,
        "chosen_by": how,
        "below": below,
        "above": above,
    });
    (line, json)
}
