//! Writes the model core's own result for one case of MODEL.md section 9 as CSV, the reference the
//! fmpy tests compare the FMU against (tests/python):
//!
//! `cargo run --example core_csv -- CASE OUT.csv [RATE_HZ]`
//!
//! Columns: time, the four inputs in force over the step that starts at that time, then every
//! output of MODEL.md section 12. Numbers are written in their shortest exact form, so a reader
//! gets the same f64 bits back.

use std::io::Write;

use bearing::model::cases::{cases, CWRU_SAMPLE_RATE};
use bearing::model::Simulation;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(case), Some(out)) = (args.first(), args.get(1)) else {
        return Err("usage: core_csv CASE(1..=5) OUT.csv [RATE_HZ]".into());
    };
    let number: u32 = case.parse()?;
    let rate: f64 = args.get(2).map_or(Ok(CWRU_SAMPLE_RATE), |r| r.parse())?;
    let case = cases()
        .into_iter()
        .find(|c| c.number == number)
        .ok_or_else(|| format!("no case {number}; cases are 1..=5"))?;
    let dt = 1.0 / rate;
    let n = (case.duration * rate).round() as usize;
    let mut sim = Simulation::new(case.params, (case.inputs)(0.0), case.settings, 0.0)?;
    let mut file = std::io::BufWriter::new(std::fs::File::create(out)?);
    writeln!(
        file,
        "time,load_x,load_y,shaft_speed,defect_width,x,y,vx,vy,ax,ay,contact_force_x,contact_force_y,contact_force,max_ball_load,loaded_balls,defect_excitation,shaft_angle,cage_angle,bpfi,bpfo,ftf,bsf"
    )?;
    for k in 0..=n {
        let t = k as f64 * dt;
        let inputs = (case.inputs)(t);
        if k > 0 {
            sim.advance_to(t)?;
        }
        let o = sim.outputs();
        writeln!(
            file,
            "{t:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            inputs.load_x, inputs.load_y, inputs.shaft_speed, inputs.defect_width,
            o.x, o.y, o.vx, o.vy, o.ax, o.ay, o.contact_force_x, o.contact_force_y, o.contact_force,
            o.max_ball_load, o.loaded_balls, o.defect_excitation, o.shaft_angle, o.cage_angle,
            o.bpfi, o.bpfo, o.ftf, o.bsf
        )?;
        // Inputs are held from this communication point to the next.
        sim.set_inputs(inputs)?;
    }
    file.flush()?;
    Ok(())
}
