//! The reference period of the one sampling rule (every command): each time step must stay
//! within 1 % of the **median** of the first steps. A mean would be pulled by the very gap it
//! should find, and then a correct step would be reported; the median of the first
//! [`REFERENCE_STEPS`] steps is not moved by a gap or a rate change, and it is known after the
//! first pass of a streamed file without keeping every time in memory.

/// How many leading steps the median is taken over.
pub const REFERENCE_STEPS: usize = 4096;

/// The first `REFERENCE_STEPS + 1` times of a column, pushed in order.
#[derive(Debug, Clone, Default)]
pub struct FirstSteps {
    t: Vec<f64>,
}

impl FirstSteps {
    /// No times yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Note the next time (kept only while fewer than `REFERENCE_STEPS + 1` are held).
    pub fn push(&mut self, t: f64) {
        if self.t.len() <= REFERENCE_STEPS {
            self.t.push(t);
        }
    }

    /// The median of the steps held (the upper median for an even count); NaN with fewer than
    /// two times.
    pub fn median(&self) -> f64 {
        let mut steps: Vec<f64> = self.t.windows(2).map(|w| w[1] - w[0]).collect();
        if steps.is_empty() {
            return f64::NAN;
        }
        steps.sort_by(f64::total_cmp);
        steps[steps.len() / 2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gap_does_not_move_the_median() {
        let mut f = FirstSteps::new();
        for t in [0.0, 1.0, 2.0, 4.0, 5.0, 6.0] {
            f.push(t);
        }
        assert_eq!(f.median(), 1.0);
        assert!(FirstSteps::new().median().is_nan());
    }
}
