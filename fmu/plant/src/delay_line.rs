//! A fixed-capacity delay line of vectors: the last `MAX_DELAY_STEPS + 1` samples, for the
//! plant's output and input latency in communication steps.

/// The largest `output_delay_steps`/`input_delay_steps` the plant accepts.
pub const MAX_DELAY_STEPS: usize = 50;

/// Ring buffer of the last `MAX_DELAY_STEPS + 1` samples of width `W`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DelayLine<const W: usize> {
    samples: [[f64; W]; MAX_DELAY_STEPS + 1],
    newest: usize,
}

impl<const W: usize> DelayLine<W> {
    /// A line whose whole history is `sample` (the value before the first push).
    pub fn filled(sample: [f64; W]) -> Self {
        DelayLine {
            samples: [sample; MAX_DELAY_STEPS + 1],
            newest: 0,
        }
    }

    /// Appends the newest sample (the oldest is dropped).
    pub fn push(&mut self, sample: [f64; W]) {
        self.newest = (self.newest + 1) % (MAX_DELAY_STEPS + 1);
        self.samples[self.newest] = sample;
    }

    /// The sample pushed `steps` pushes ago (0: the newest), `steps` ≤ `MAX_DELAY_STEPS`.
    pub fn delayed(&self, steps: usize) -> &[f64; W] {
        let len = MAX_DELAY_STEPS + 1;
        &self.samples[(self.newest + len - steps.min(MAX_DELAY_STEPS)) % len]
    }

    /// The whole history, newest first (`MAX_DELAY_STEPS + 1` samples of `W` values), as
    /// saved in a serialized FMU state.
    pub fn history(&self) -> Vec<Vec<f64>> {
        (0..=MAX_DELAY_STEPS)
            .map(|steps| self.delayed(steps).to_vec())
            .collect()
    }

    /// The line whose [`DelayLine::history`] is `history`; the error says what is wrong
    /// (sample count, a sample's width, a non-finite value).
    pub fn from_history(history: &[Vec<f64>]) -> Result<Self, String> {
        if history.len() != MAX_DELAY_STEPS + 1 {
            return Err(format!(
                "has {} samples, expected {}",
                history.len(),
                MAX_DELAY_STEPS + 1
            ));
        }
        let mut line = DelayLine::filled([0.0; W]);
        // Oldest first, so that the newest ends at `newest`.
        for (age, sample) in history.iter().enumerate().rev() {
            let sample: [f64; W] = sample
                .as_slice()
                .try_into()
                .map_err(|_| format!("sample {age} has {} values, expected {W}", sample.len()))?;
            if sample.iter().any(|v| !v.is_finite()) {
                return Err(format!("sample {age} is not finite"));
            }
            line.push(sample);
        }
        Ok(line)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn returns_the_sample_k_pushes_ago_and_round_trips() {
        let mut line = DelayLine::<2>::filled([-1.0, -1.0]);
        for k in 0..120 {
            line.push([k as f64, 0.5 * k as f64]);
        }
        assert_eq!(line.delayed(0), &[119.0, 59.5]);
        assert_eq!(line.delayed(MAX_DELAY_STEPS), &[69.0, 34.5]);
        let history = line.history();
        assert_eq!(history[0], [119.0, 59.5]);
        let restored = DelayLine::<2>::from_history(&history).expect("a valid history");
        for steps in 0..=MAX_DELAY_STEPS {
            assert_eq!(restored.delayed(steps), line.delayed(steps));
        }
        assert_eq!(
            DelayLine::<2>::from_history(&history[1..]),
            Err("has 50 samples, expected 51".to_owned())
        );
        let mut narrow = history.clone();
        narrow[4].pop();
        assert_eq!(
            DelayLine::<2>::from_history(&narrow),
            Err("sample 4 has 1 values, expected 2".to_owned())
        );
        let mut nan = history;
        nan[7][1] = f64::NAN;
        assert_eq!(
            DelayLine::<2>::from_history(&nan),
            Err("sample 7 is not finite".to_owned())
        );
        let fresh = DelayLine::<1>::filled([3.0]);
        assert_eq!(fresh.delayed(7), &[3.0]);
    }
}
