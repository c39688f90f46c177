//! Running the model core over a record: settle, then sample at a fixed rate.

use bearing::model::{BearingParams, Inputs, Outputs, Simulation, SimulationSettings};

use crate::error::CliError;

/// One simulated record: the bearing, its (constant) inputs and how it is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSpec {
    /// Bearing parameters (SI).
    pub params: BearingParams,
    /// Loads \[N\], shaft speed \[rad/s\], defect width \[m\], held for the whole run.
    pub inputs: Inputs,
    /// Solver settings.
    pub settings: SimulationSettings,
    /// Time simulated and discarded before recording, so the start transient decays \[s\].
    pub settle: f64,
    /// Length of the record \[s\].
    pub duration: f64,
    /// Sample rate of the record \[Hz\].
    pub sample_rate: f64,
}

impl RunSpec {
    /// Number of samples N = round(duration · sample rate).
    pub fn sample_count(&self) -> usize {
        (self.duration * self.sample_rate).round() as usize
    }

    /// Time of sample k: settle + k / sample rate \[s\] (computed, not accumulated).
    pub fn sample_time(&self, k: usize) -> f64 {
        self.settle + k as f64 / self.sample_rate
    }

    /// Checks the sampling options; the message names the option and its value.
    pub fn validate(&self) -> Result<(), CliError> {
        let check = |name: &str, value: f64, ok: bool, rule: &str| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(CliError::Usage(format!("--{name} {value}: {rule}")))
            }
        };
        check("settle", self.settle, self.settle >= 0.0, "must be >= 0 s")?;
        check(
            "duration",
            self.duration,
            self.duration > 0.0,
            "must be > 0 s",
        )?;
        check(
            "sample-rate",
            self.sample_rate,
            self.sample_rate > 0.0,
            "must be > 0 Hz",
        )?;
        if self.sample_count() < 2 {
            return Err(CliError::Usage(format!(
                "--duration {} s at --sample-rate {} Hz gives {} samples, at least 2 needed",
                self.duration,
                self.sample_rate,
                self.sample_count()
            )));
        }
        Ok(())
    }

    fn start(&self) -> Result<Simulation, CliError> {
        self.validate()?;
        let mut simulation = Simulation::new(self.params, self.inputs, self.settings, 0.0)?;
        simulation
            .advance_to(self.settle)
            .map_err(|e| CliError::Simulation(format!("while settling: {e}")))?;
        Ok(simulation)
    }

    /// Runs and calls `sample(k, t, outputs)` for each of the N samples.
    pub fn run(&self, mut sample: impl FnMut(usize, f64, &Outputs)) -> Result<(), CliError> {
        let mut simulation = self.start()?;
        for k in 0..self.sample_count() {
            let t = self.sample_time(k);
            simulation
                .advance_to(t)
                .map_err(|e| CliError::Simulation(e.to_string()))?;
            sample(k, t, &simulation.outputs());
        }
        Ok(())
    }

    /// Every output at every sample.
    pub fn record(&self) -> Result<Recording, CliError> {
        let n = self.sample_count();
        let mut recording = Recording {
            time: Vec::with_capacity(n),
            outputs: Vec::with_capacity(n),
        };
        self.run(|_, t, o| {
            recording.time.push(t);
            recording.outputs.push(*o);
        })?;
        Ok(recording)
    }

    /// The x-acceleration ẍ \[m/s²\] only (the signal of the paper's statistics).
    pub fn x_acceleration(&self) -> Result<Vec<f64>, CliError> {
        self.sampled(|o| o.ax)
    }

    /// One output, `pick(outputs)`, at every sample.
    pub fn sampled(&self, pick: impl Fn(&Outputs) -> f64) -> Result<Vec<f64>, CliError> {
        let mut values = Vec::with_capacity(self.sample_count());
        self.run(|_, _, o| values.push(pick(o)))?;
        Ok(values)
    }
}

/// Runs `work` on `threads` worker threads; None: on rayon's global pool (all cores).
pub fn on_threads<T: Send>(
    threads: Option<usize>,
    work: impl FnOnce() -> T + Send,
) -> Result<T, CliError> {
    match threads {
        Some(0) => Err(CliError::Usage("--threads 0: must be >= 1".into())),
        Some(n) => Ok(rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| CliError::Usage(format!("--threads {n}: {e}")))?
            .install(work)),
        None => Ok(work()),
    }
}

/// A sampled record of all outputs.
#[derive(Clone, Debug, Default)]
pub struct Recording {
    /// Sample times \[s\].
    pub time: Vec<f64>,
    /// Outputs at those times.
    pub outputs: Vec<Outputs>,
}

impl Recording {
    /// x-acceleration \[m/s²\].
    pub fn x_acceleration(&self) -> Vec<f64> {
        self.outputs.iter().map(|o| o.ax).collect()
    }
}
