//! ROS map_server maps: a YAML description and an image (PGM, P5 or P2, or PNG).
//!
//! Occupancy follows map_server's rule: a pixel of value v has p = (255 − v)/255 (v/255 with
//! `negate: 1`); p > `occupied_thresh` is occupied, p < `free_thresh` free, anything between
//! unknown. Colour images are read as their luma, as map_server averages the channels.

use glam::DVec2;
use serde::Deserialize;

use super::{MapError, Occupancy, OccupancyGrid};

/// The YAML file as map_server reads it. Keys it does not know are ignored, as map_server does.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct MapYaml {
    /// The image, relative to the YAML file.
    pub image: String,
    pub resolution: f64,
    /// x, y of the lower-left corner of the lower-left pixel, and a yaw.
    pub origin: Vec<f64>,
    #[serde(default)]
    pub negate: u8,
    pub occupied_thresh: f64,
    pub free_thresh: f64,
    #[serde(default)]
    pub mode: Option<String>,
}

impl MapYaml {
    /// Reads and checks the YAML text; `file` names it in messages.
    pub fn parse(text: &str, file: &str) -> Result<MapYaml, MapError> {
        let yaml: MapYaml = serde_yaml_ng::from_str(text)
            .map_err(|e| MapError::new(file, format!("not a map_server map: {e}")))?;
        yaml.check(file)?;
        Ok(yaml)
    }

    fn check(&self, file: &str) -> Result<(), MapError> {
        let bad =
            |key: &str, message: String| MapError::new(file, format!("key `{key}`: {message}"));
        if !(self.resolution.is_finite() && self.resolution > 0.0) {
            return Err(bad(
                "resolution",
                format!("must be greater than 0, got {}", self.resolution),
            ));
        }
        if self.origin.len() != 3 || self.origin.iter().any(|v| !v.is_finite()) {
            return Err(bad(
                "origin",
                "must be [x, y, yaw], three finite numbers".into(),
            ));
        }
        if self.origin[2] != 0.0 {
            return Err(bad(
                "origin",
                format!(
                    "a yaw of {} is not supported: only maps aligned with the axes (yaw 0)",
                    self.origin[2]
                ),
            ));
        }
        if self.negate > 1 {
            return Err(bad(
                "negate",
                format!("must be 0 or 1, got {}", self.negate),
            ));
        }
        let unit = |v: f64| (0.0..=1.0).contains(&v);
        if !unit(self.free_thresh)
            || !unit(self.occupied_thresh)
            || self.free_thresh > self.occupied_thresh
        {
            return Err(bad(
                "free_thresh",
                format!(
                    "thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1, got free_thresh {} and occupied_thresh {}",
                    self.free_thresh, self.occupied_thresh
                ),
            ));
        }
        match self.mode.as_deref() {
            None | Some("trinary") | Some("scale") => Ok(()),
            Some("raw") => Err(bad(
                "mode",
                "`raw` maps (cell values as occupancy) are not supported; use trinary or scale"
                    .into(),
            )),
            Some(other) => Err(bad(
                "mode",
                format!("unknown mode `{other}` (expected trinary, scale or raw)"),
            )),
        }
    }

    pub fn origin(&self) -> DVec2 {
        DVec2::new(self.origin[0], self.origin[1])
    }

    /// map_server's decision for one pixel value.
    pub fn occupancy(&self, value: u8) -> Occupancy {
        let v = value as f64 / 255.0;
        let p = if self.negate == 1 { v } else { 1.0 - v };
        if p > self.occupied_thresh {
            Occupancy::Occupied
        } else if p < self.free_thresh {
            Occupancy::Free
        } else {
            Occupancy::Unknown
        }
    }

    /// The map's cells from the image's bytes; `image_file` names the image in messages.
    pub fn grid(&self, image: &[u8], image_file: &str) -> Result<OccupancyGrid, MapError> {
        let decoded = image::load_from_memory(image)
            .map_err(|e| MapError::new(image_file, format!("cannot read the map image: {e}")))?
            .into_luma8();
        let (width, height) = decoded.dimensions();
        if width == 0 || height == 0 {
            return Err(MapError::new(image_file, "the map image is empty"));
        }
        // Image rows run from the top; the grid's from the bottom.
        let cells = (0..height)
            .rev()
            .flat_map(|row| (0..width).map(move |i| (i, row)))
            .map(|(i, row)| self.occupancy(decoded.get_pixel(i, row).0[0]))
            .collect();
        Ok(OccupancyGrid {
            width,
            height,
            resolution: self.resolution,
            origin: self.origin(),
            cells,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const YAML: &str = "image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn pixels_follow_map_servers_thresholds() {
        let yaml = MapYaml::parse(YAML, "m.yaml").unwrap();
        assert_eq!(yaml.occupancy(0), Occupancy::Occupied);
        assert_eq!(yaml.occupancy(254), Occupancy::Free);
        assert_eq!(yaml.occupancy(205), Occupancy::Unknown);
        let negated = MapYaml { negate: 1, ..yaml };
        assert_eq!(negated.occupancy(0), Occupancy::Free);
        assert_eq!(negated.occupancy(255), Occupancy::Occupied);
    }

    #[test]
    fn the_top_image_row_is_the_top_map_row() {
        let yaml = MapYaml::parse(YAML, "m.yaml").unwrap();
        // P2 (ASCII) 3x2: top row black, free, free; bottom row free, free, grey.
        let pgm = b"P2\n3 2\n255\n0 254 254\n254 254 205\n";
        let grid = yaml.grid(pgm, "m.pgm").unwrap();
        assert_eq!((grid.width, grid.height), (3, 2));
        assert_eq!(grid.at(0, 1), Occupancy::Occupied);
        assert_eq!(grid.at(2, 0), Occupancy::Unknown);
        assert_eq!(grid.at(0, 0), Occupancy::Free);
        assert_eq!(grid.extent().max, DVec2::new(0.5, 3.0));
    }

    #[test]
    fn bad_descriptions_are_refused_by_key() {
        let cases = [
            (YAML.replace("0.5", "0"), "`resolution`"),
            (YAML.replace("resolution: 0.5\n", ""), "resolution"),
            (YAML.replace("[-1.0, 2.0, 0.0]", "[-1.0, 2.0, 0.3]"), "yaw"),
            (YAML.replace("0.196", "0.9"), "free_thresh"),
            (YAML.to_string() + "mode: raw\n", "raw"),
            ("image: [".to_string(), "not a map_server map"),
        ];
        for (text, expected) in cases {
            let e = MapYaml::parse(&text, "m.yaml").unwrap_err().to_string();
            assert!(e.starts_with("m.yaml: ") && e.contains(expected), "{e}");
            assert_eq!(e.lines().count(), 1, "{e}");
        }
        let yaml = MapYaml::parse(YAML, "m.yaml").unwrap();
        let e = yaml
            .grid(b"P5\n4 4\n255\n\x00", "m.pgm")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("m.pgm: cannot read the map image"), "{e}");
    }
}
