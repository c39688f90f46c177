mod error;
mod mat;
use bearing::signal::*;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let fs: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let band: Option<Band> = std::env::args().nth(3).map(|s| { let v: Vec<f64> = s.split(':').map(|x| x.parse().unwrap()).collect(); Band{low:v[0],high:v[1]} });
    let rec = mat::read_cwru(std::path::Path::new(&path), mat::Channel::DriveEnd).unwrap();
    let factor = (fs / 12000.0).round() as usize;
    let x = decimate(&rec.samples, factor).unwrap();
    let fs = fs / factor as f64;
    println!("{:?} rpm {:?} n {}", Statistics::of(&x).unwrap(), rec.rpm, x.len());
    let s = envelope_spectrum(&x, fs, band).unwrap();
    let fr = rec.rpm.unwrap() / 60.0;
    let g = 8.0/38.5;
    let bpfi = 9.0*fr*(1.0+g)/2.0; let bpfo = 9.0*fr*(1.0-g)/2.0; let ftf = fr*(1.0-g)/2.0; let bsf = fr*38.5/16.0*(1.0-g*g);
    println!("strongest 100-600: {:?}", s.strongest_line(100.0, 600.0));
    for (name, f) in [("fr", fr), ("ftf", ftf), ("bpfo", bpfo), ("bpfi", bpfi), ("2bsf", 2.0*bsf)] {
        for h in 1..=3 {
            let fh = f * h as f64;
            let tol = 0.03 * fh;
            let l = s.line_near(fh, tol.max(2.0*s.frequency_step)).unwrap();
            let med = s.local_median(l.frequency, (0.1*fh).max(10.0));
            println!("{name} x{h} theory {fh:.2} found {:.2} amp {:.4e} prom {:.1}", l.frequency, l.amplitude, l.amplitude/med);
        }
    }
}
