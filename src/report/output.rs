//! Writing the report: `report.json`, `REPORT.md` and one plot per technique.

use std::path::Path;

use anyhow::{Context, Result};

use crate::Row;

/// A technique's measurements and what to say about them.
pub struct Section {
    pub technique: &'static str,
    pub title: &'static str,
    pub intro: String,
    /// What the reference has in common with the technique it checks (its model, data, shortcuts),
    /// so a reader knows what the error measures.
    pub shares: &'static str,
    pub rows: Vec<Row>,
    /// Extra Markdown tables.
    pub tables: Vec<String>,
}

/// `cpu_adapter`: the adapter is a CPU rasteriser, whose timestamps the rows leave out.
pub fn write(
    dir: &Path,
    sections: &[Section],
    bench: Option<&crate::bench::Bench>,
    adapter: &str,
    quick: bool,
    cpu_adapter: bool,
) -> Result<()> {
    let rows: Vec<&Row> = sections.iter().flat_map(|s| &s.rows).collect();
    let mut json = serde_json::json!({
        "adapter": adapter,
        "quick": quick,
        "cpu_adapter": cpu_adapter,
        "rows": rows,
    });
    if let Some(bench) = bench {
        json["bench"] = bench.json.clone();
    }
    let path = dir.join("report.json");
    std::fs::write(&path, serde_json::to_string_pretty(&json)?)
        .with_context(|| format!("writing {}", path.display()))?;

    let mut md = format!(
        "# Error against run time\n\nMeasured by `cargo run {}--bin report -- {}--out DIR` on \
         {adapter}. Each section says what its reference is and what it has in common with the \
         technique it checks, so what its error measures; `setting` = `default` rows are the shipped \
         defaults.\n",
        // A dev build (dependencies at opt-level 2, the reference at 3) measures the same errors; GPU
        // times come from timestamp queries either way.
        if cfg!(debug_assertions) {
            ""
        } else {
            "--release "
        },
        if quick { "--quick " } else { "" }
    );
    if cpu_adapter {
        md.push_str(
            "\nThis adapter is a CPU rasteriser: its passes are timed by wall clock, each submitted \
             and waited for (`runtime::timing`), the same kind of figure as the wall time, so the \
             tables leave GPU time out (`report.json` keeps it as `pass_ms`) and the plots use wall \
             time.\n",
        );
    }
    for section in sections {
        md.push_str(&format!(
            "\n## {}\n\n{}\n\n**What the reference shares with the technique.** {}\n\n",
            section.title, section.intro, section.shares
        ));
        md.push_str("| setting | error | metric | GPU ms | wall ms |\n|---|---|---|---|---|\n");
        for row in &section.rows {
            let (error, unit) = shown_error(row);
            // Errors far below a hundredth of the unit in scientific notation, not as 0.00.
            let error = match error != 0.0 && error.abs() < 0.01 {
                true => format!("{error:.2e}"),
                false => format!("{error:.2}"),
            };
            md.push_str(&format!(
                "| {} | {error}{unit} | {} | {} | {:.2} |\n",
                row.setting,
                row.metric,
                row.gpu_ms.map_or("-".into(), |ms| format!("{ms:.3}")),
                row.cpu_ms
            ));
        }
        let plot = format!("{}.png", section.technique);
        plot_section(&dir.join(&plot), section)?;
        md.push_str(&format!("\n![error against time]({plot})\n"));
        for table in &section.tables {
            md.push_str(&format!("\n{table}"));
        }
    }
    if let Some(bench) = bench {
        md.push_str(&bench.markdown);
    }
    let path = dir.join("REPORT.md");
    std::fs::write(&path, md).with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

/// Error (%, on a log axis: the settings that matter and the ones switched off differ by orders of
/// magnitude) against GPU time (wall time without timestamps), one labelled point per setting.
fn plot_section(path: &Path, section: &Section) -> Result<()> {
    use plotters::prelude::*;
    let font = register_font();
    let time = |r: &Row| r.gpu_ms.unwrap_or(r.cpu_ms);
    let points: Vec<(f64, f64, &str)> = section
        .rows
        .iter()
        .map(|r| (time(r), shown_error(r).0, r.setting.as_str()))
        .filter(|(t, e, _)| t.is_finite() && e.is_finite())
        .collect();
    let x_max = points.iter().map(|p| p.0).fold(0.0, f64::max) * 1.15 + 1e-6;
    let y_max = points.iter().map(|p| p.1).fold(0.0, f64::max).max(1e-3) * 1.6;
    let y_min = points
        .iter()
        .map(|p| p.1)
        .filter(|&e| e > 0.0)
        .fold(f64::INFINITY, f64::min)
        .min(y_max / 2.0)
        * 0.6;
    // Drawn into memory and written by `image`: plotters' own encoder would build a second `image`.
    const SIZE: (u32, u32) = (900, 560);
    let mut pixels = vec![0u8; SIZE.0 as usize * SIZE.1 as usize * 3];
    let root = BitMapBackend::with_buffer(&mut pixels, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let draw = || -> std::result::Result<(), Box<dyn std::error::Error>> {
        let mut builder = ChartBuilder::on(&root);
        builder.margin(20);
        if font {
            builder.x_label_area_size(45).y_label_area_size(60).caption(
                format!("{}: error against time", section.title),
                ("sans-serif", 22),
            );
        }
        // Ticks at 1, 2 and 5 of each decade: plotters' own for a log axis crowd around the decades.
        let ticks = log_ticks(y_min, y_max);
        let mut chart = builder.build_cartesian_2d(
            0.0..x_max,
            (y_min..y_max).log_scale().with_key_points(ticks),
        )?;
        let mut mesh = chart.configure_mesh();
        if font {
            mesh.x_desc(if section.rows.iter().all(|r| r.gpu_ms.is_none()) {
                "wall time (ms)"
            } else {
                "GPU time per frame (ms)"
            })
            .y_desc(match section.rows.first().map(|r| shown_error(r).1) {
                Some(" px") => "error (px)",
                Some("") => "count",
                _ => "error (%)",
            });
        } else {
            mesh.disable_x_axis().disable_y_axis();
        }
        mesh.draw()?;
        chart.draw_series(
            points
                .iter()
                .map(|&(x, y, _)| Circle::new((x, y.max(y_min)), 5, BLUE.filled())),
        )?;
        if font {
            // Labels beside their points (to the left in the right half, so none runs off the
            // edge), staggered (by factors, on the log axis) so neighbours do not overprint.
            use plotters::style::text_anchor::{HPos, Pos, VPos};
            let step = (y_max / y_min).powf(1.0 / 28.0);
            chart.draw_series(points.iter().enumerate().map(|(i, &(x, y, label))| {
                let offset = step.powf((i % 3) as f64 + 0.5);
                let right_half = x > 0.5 * x_max;
                let (dx, anchor) = match right_half {
                    true => (-0.01 * x_max, HPos::Right),
                    false => (0.01 * x_max, HPos::Left),
                };
                let style = ("sans-serif", 14)
                    .into_font()
                    .into_text_style(&root)
                    .pos(Pos::new(anchor, VPos::Center));
                Text::new(label.to_string(), (x + dx, y.max(y_min) * offset), style)
            }))?;
        }
        Ok(())
    };
    draw().map_err(|e| anyhow::anyhow!("plotting {}: {e}", path.display()))?;
    root.present()
        .map_err(|e| anyhow::anyhow!("plotting {}: {e}", path.display()))?;
    drop(root);
    image::save_buffer(path, &pixels, SIZE.0, SIZE.1, image::ColorType::Rgb8)
        .with_context(|| format!("writing {}", path.display()))
}

/// The values 1, 2 and 5 times a power of ten within `low..high` (the ends and their middle where
/// fewer than two fall inside).
fn log_ticks(low: f64, high: f64) -> Vec<f64> {
    let first = low.max(1e-300).log10().floor() as i32;
    let last = high.max(1e-300).log10().ceil() as i32;
    let out: Vec<f64> = (first..=last)
        .flat_map(|e| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(e)))
        .filter(|&v| v >= low && v <= high)
        .collect();
    match out.len() {
        0 | 1 => vec![low, (low * high).sqrt(), high],
        _ => out,
    }
}

/// Registers a system font for the plots' text; without one the plots have no labels.
fn register_font() -> bool {
    static FONT: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *FONT.get_or_init(|| {
        let Some(bytes) = viewer::FONT_PATHS
            .iter()
            .find_map(|p| std::fs::read(p).ok())
        else {
            eprintln!("report: no system font; plots carry no labels");
            return false;
        };
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, bytes)
            .is_ok()
    })
}

/// A row's error as the tables and plots show it: pixels for `*_px` metrics, else a percentage of the
/// relative error.
fn shown_error(row: &Row) -> (f64, &'static str) {
    match row.metric {
        m if m.ends_with("_px") => (row.error, " px"),
        // A count, as it is.
        "non_finite" => (row.error, ""),
        _ => (100.0 * row.error, "%"),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn log_ticks_are_one_two_and_five_of_each_decade_in_range() {
        let ticks = super::log_ticks(0.6, 48.0);
        assert_eq!(ticks, vec![1.0, 2.0, 5.0, 10.0, 20.0]);
        assert_eq!(super::log_ticks(0.03, 0.04).len(), 3);
    }
}
