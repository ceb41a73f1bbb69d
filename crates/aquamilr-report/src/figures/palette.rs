//! Series colours and markers: the Okabe–Ito colours (readable by colour-blind readers, no
//! yellow on white), then a few more, cycled with the marker shape so any two series differ.

use plotters::style::RGBColor;

/// How many colours there are before they repeat.
pub const COLOUR_COUNT: usize = 10;

/// Series colours in the order they are handed out.
const COLOURS: [RGBColor; COLOUR_COUNT] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(230, 159, 0),   // orange
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
    RGBColor(140, 86, 75),   // brown
    RGBColor(150, 150, 20),  // olive
    RGBColor(120, 120, 120), // grey
];

/// The shape drawn at a data point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// A filled circle.
    Circle,
    /// A filled triangle.
    Triangle,
    /// A filled square.
    Square,
    /// A cross.
    Cross,
}

const MARKERS: [Marker; 4] = [Marker::Circle, Marker::Triangle, Marker::Square, Marker::Cross];

/// The colour of series `index`.
pub fn colour(index: usize) -> RGBColor {
    COLOURS[index % COLOURS.len()]
}

/// The marker of series `index` (changes each time the colours wrap around, and in step with
/// them before that, so neither alone has to tell series apart).
pub fn marker(index: usize) -> Marker {
    MARKERS[(index + index / COLOURS.len()) % MARKERS.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_two_of_the_first_forty_series_look_alike() {
        let looks: Vec<_> = (0..40).map(|i| (colour(i), marker(i))).collect();
        for (i, a) in looks.iter().enumerate() {
            assert!(looks[i + 1..].iter().all(|b| b != a), "series {i} repeats");
        }
    }
}
