//! Moving AI Lab benchmark maps (`.map`) and scenarios (`.scen`), after N. Sturtevant,
//! "Benchmarks for Grid-Based Pathfinding", IEEE TCIAIG 4(2), 2012.
//!
//! Read here rather than with the `movingai` crate: its parser panics on a malformed file
//! (`expect` on every number, no check of the row count), and a bad input file must be a
//! one-line error. A map has resolution 1 and its origin at (0, 0); row 0 of the file is the top.
//! A scenario's (x, y) is a cell with y counted from the top.

use glam::DVec2;

use super::{MapError, Occupancy, OccupancyGrid};

/// Parses a `.map` file's text; `file` names it in messages.
pub fn parse_map(text: &str, file: &str) -> Result<OccupancyGrid, MapError> {
    let bad = |message: String| MapError::new(file, message);
    let mut lines = text.lines().enumerate();
    let (mut width, mut height) = (None, None);
    for (n, line) in lines.by_ref() {
        let mut words = line.split_whitespace();
        match (words.next(), words.next()) {
            (Some("map"), None) => break,
            (Some("type"), Some(_)) => {}
            (Some(key @ ("height" | "width")), Some(value)) => {
                let v: u32 = value.parse().ok().filter(|&v| v > 0).ok_or_else(|| {
                    bad(format!(
                        "line {}: `{key}` must be a positive whole number, got `{value}`",
                        n + 1
                    ))
                })?;
                if key == "height" {
                    height = Some(v);
                } else {
                    width = Some(v);
                }
            }
            _ => {
                return Err(bad(format!(
                    "line {}: expected `type`, `height`, `width` or `map`, got `{line}`",
                    n + 1
                )))
            }
        }
    }
    let (Some(width), Some(height)) = (width, height) else {
        return Err(bad(
            "the header needs `height`, `width` and then `map`".into()
        ));
    };
    let rows: Vec<(usize, &str)> = lines.map(|(n, l)| (n, l.trim_end_matches('\r'))).collect();
    if rows.len() < height as usize {
        return Err(bad(format!(
            "the map has {} rows, the header says {height}",
            rows.len()
        )));
    }
    let mut cells = vec![Occupancy::Free; width as usize * height as usize];
    for (k, (n, row)) in rows.iter().take(height as usize).enumerate() {
        if row.chars().count() != width as usize {
            return Err(bad(format!(
                "line {}: the row has {} cells, the header says {width}",
                n + 1,
                row.chars().count()
            )));
        }
        let j = height as usize - 1 - k;
        for (i, c) in row.chars().enumerate() {
            cells[j * width as usize + i] = match c {
                '.' | 'G' | 'S' => Occupancy::Free,
                '@' | 'O' | 'T' | 'W' => Occupancy::Occupied,
                other => {
                    return Err(bad(format!(
                        "line {}: unknown terrain `{other}` (expected . G S @ O T W)",
                        n + 1
                    )))
                }
            };
        }
    }
    Ok(OccupancyGrid {
        width,
        height,
        resolution: 1.0,
        origin: DVec2::ZERO,
        cells,
    })
}

/// One line of a `.scen` file.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub bucket: u32,
    /// Cells (x, y), y counted from the top of the map.
    pub start: (u32, u32),
    pub goal: (u32, u32),
    /// The benchmark's optimal length: octile moves, no corner cutting.
    pub optimal_length: f64,
}

impl Scenario {
    /// The world position of a scenario cell's centre in `map`.
    pub fn centre(map: &OccupancyGrid, cell: (u32, u32)) -> DVec2 {
        map.centre(cell.0, map.height - 1 - cell.1)
    }
}

/// Parses a `.scen` file's text and checks each scenario against `map`.
pub fn parse_scen(text: &str, file: &str, map: &OccupancyGrid) -> Result<Vec<Scenario>, MapError> {
    let mut scenarios = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim_end_matches('\r');
        if line.trim().is_empty() || (n == 0 && line.starts_with("version")) {
            continue;
        }
        let at = |message: String| MapError::new(file, format!("line {}: {message}", n + 1));
        let fields: Vec<&str> = line.split('\t').collect();
        if fields.len() != 9 {
            return Err(at(format!(
                "expected 9 tab-separated fields, got {}",
                fields.len()
            )));
        }
        let whole = |k: usize| {
            fields[k].trim().parse::<u32>().map_err(|_| {
                at(format!(
                    "field {} must be a whole number, got `{}`",
                    k + 1,
                    fields[k]
                ))
            })
        };
        if (whole(2)?, whole(3)?) != (map.width, map.height) {
            return Err(at(format!(
                "the scenario is for a {}x{} map, this map is {}x{}",
                fields[2], fields[3], map.width, map.height
            )));
        }
        let optimal_length = fields[8]
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| {
                at(format!(
                    "the optimal length must be a number >= 0, got `{}`",
                    fields[8]
                ))
            })?;
        let scenario = Scenario {
            bucket: whole(0)?,
            start: (whole(4)?, whole(5)?),
            goal: (whole(6)?, whole(7)?),
            optimal_length,
        };
        for (what, (x, y)) in [("start", scenario.start), ("goal", scenario.goal)] {
            if x >= map.width || y >= map.height {
                return Err(at(format!("the {what} ({x}, {y}) lies outside the map")));
            }
            if map.at(x, map.height - 1 - y) != Occupancy::Free {
                return Err(at(format!("the {what} ({x}, {y}) is on a blocked cell")));
            }
        }
        scenarios.push(scenario);
    }
    Ok(scenarios)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MAP: &str = "type octile\nheight 2\nwidth 3\nmap\n.@T\n..G\n";

    #[test]
    fn rows_run_from_the_top_and_terrain_is_classified() {
        let map = parse_map(MAP, "t.map").unwrap();
        assert_eq!((map.width, map.height, map.resolution), (3, 2, 1.0));
        assert_eq!(map.at(1, 1), Occupancy::Occupied);
        assert_eq!(map.at(2, 1), Occupancy::Occupied);
        assert_eq!(map.at(2, 0), Occupancy::Free);
        assert_eq!(Scenario::centre(&map, (0, 0)), DVec2::new(0.5, 1.5));
    }

    #[test]
    fn malformed_maps_and_scenarios_are_one_line_errors() {
        for (text, expected) in [
            (
                "type octile\nheight 3\nwidth 3\nmap\n...\n...\n",
                "2 rows, the header says 3",
            ),
            ("type octile\nheight 1\nwidth 3\nmap\n..\n", "2 cells"),
            ("type octile\nheight x\nwidth 3\nmap\n", "`height` must be"),
            (
                "type octile\nheight 1\nwidth 1\nmap\n?\n",
                "unknown terrain",
            ),
            ("hello\n", "line 1"),
        ] {
            let e = parse_map(text, "t.map").unwrap_err().to_string();
            assert!(e.starts_with("t.map: ") && e.contains(expected), "{e}");
        }
        let map = parse_map(MAP, "t.map").unwrap();
        for (line, expected) in [
            ("0\tt.map\t3\t2\t0\t0\t1\t0\t1", "blocked"),
            ("0\tt.map\t3\t2\t0\t0\t5\t1\t1", "outside the map"),
            ("0\tt.map\t4\t2\t0\t0\t0\t1\t1", "4x2 map"),
            ("0\tt.map\t3\t2\t0\t0", "9 tab-separated"),
        ] {
            let e = parse_scen(&format!("version 1\n{line}\n"), "t.scen", &map).unwrap_err();
            assert!(
                e.to_string().contains("line 2") && e.to_string().contains(expected),
                "{e}"
            );
        }
        let ok = parse_scen("version 1\n3\tt.map\t3\t2\t0\t1\t2\t1\t2\n", "t.scen", &map).unwrap();
        assert_eq!(ok[0].bucket, 3);
        assert_eq!(ok[0].goal, (2, 1));
    }
}
