use controller::simulation::{run::simulate, scenario::Scenario, summary::Summary};
mod output {
    pub mod csv;
}
fn main() {
    let path = std::env::args().nth(1);
    let s = match path {
        Some(p) => Scenario::from_path(std::path::Path::new(&p)).unwrap(),
        None => Scenario::paper(),
    };
    let t = std::time::Instant::now();
    let run = simulate(&s, |_| {});
    eprintln!("{:?}", t.elapsed());
    let mut f = std::io::BufWriter::new(std::fs::File::create("/tmp/traj.csv").unwrap());
    output::csv::write(&run, &mut f).unwrap();
    print!("{}", Summary::new(&s, &run).text());
}
