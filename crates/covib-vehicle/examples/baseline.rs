//! Prints the baseline truck's coefficients and modes.
fn main() {
    let a = covib_vehicle::analyze(&covib_vehicle::Params::baseline()).expect("baseline analyzes");
    println!("{:?}", a.coefficients);
    for m in &a.modes {
        println!(
            "{:8.3} Hz  zeta {:.3}  oscillatory {}",
            m.frequency_hz, m.damping_ratio, m.oscillatory
        );
    }
}
