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

    /// Appends the raw contents (position of the newest, then the samples) to `out`.
    pub fn write(&self, out: &mut Vec<f64>) {
        out.push(self.newest as f64);
        for sample in &self.samples {
            out.extend_from_slice(sample);
        }
    }

    /// Number of f64 values [`DelayLine::write`] appends.
    pub const STATE_LEN: usize = 1 + W * (MAX_DELAY_STEPS + 1);

    /// Restores what [`DelayLine::write`] wrote (`data.len() == STATE_LEN`); `None` if invalid.
    pub fn read(data: &[f64]) -> Option<Self> {
        let newest = data.first().copied()?;
        if data.len() != Self::STATE_LEN
            || !(0.0..=MAX_DELAY_STEPS as f64).contains(&newest)
            || newest.fract() != 0.0
        {
            return None;
        }
        let mut line = DelayLine::filled([0.0; W]);
        line.newest = newest as usize;
        for (sample, chunk) in line.samples.iter_mut().zip(data[1..].chunks_exact(W)) {
            sample.copy_from_slice(chunk);
        }
        Some(line)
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
        let mut data = Vec::new();
        line.write(&mut data);
        assert_eq!(DelayLine::<2>::read(&data), Some(line));
        assert_eq!(DelayLine::<2>::read(&data[1..]), None);
        let fresh = DelayLine::<1>::filled([3.0]);
        assert_eq!(fresh.delayed(7), &[3.0]);
    }
}
