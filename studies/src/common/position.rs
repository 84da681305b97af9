//! The panel every figure against position on the bridge is drawn on: one x-axis label and
//! window, the supports and the crack marked and labelled, and the band where a
//! damage-location peak is searched.

use fmu::model::Params;
use report::plot::{Band, Panel, VLine};

/// The x-axis label of every position figure.
pub const X_LABEL: &str = "position on the bridge (m from the left support)";
/// The x window of the position figures, m: the bridge and one vehicle length either side.
pub const WINDOW: (f64, f64) = (-4.0, 24.0);

/// A panel against position on the bridge: [`WINDOW`], supports and crack of `p` marked and
/// labelled; y values are multiplied by `y_scale` (1e6: m drawn in um).
pub fn position_panel(title: &str, y_label: &str, y_scale: f64, p: &Params) -> Panel {
    let mut panel = Panel::new(title, X_LABEL, y_label, y_scale);
    panel.vlines = vec![
        VLine::labelled(0.0, "support"),
        VLine::labelled(p.span, "support"),
        VLine::labelled(p.crack_position, &format!("crack {} m", p.crack_position)),
    ];
    panel.x_range = Some(WINDOW);
    panel
}

/// Marks where a damage-location peak is searched: `margin` m inside each support.
pub fn search_window(panel: &mut Panel, p: &Params, margin: f64) {
    panel.bands.push(Band {
        lo: margin,
        hi: p.span - margin,
        label: format!("peak search, {} to {} m", margin, p.span - margin),
    });
}
