fn main() {
    let a: Vec<String> = std::env::args().collect();
    let spec = agile_wrist_ident::excite::ExcitationSpec { iterations: a[1].parse().unwrap(), restarts: a[2].parse().unwrap(), harmonics: a[3].parse().unwrap(), max_tilt: a[4].parse::<f64>().unwrap().to_radians(), ..Default::default() };
    let ev = agile_wrist_ident::excite::Evaluator::Generated;
    let out = agile_wrist_ident::excite::design(&spec, &ev);
    match out {
        Ok(x) => println!("cond {} start {} evals {} elapsed {:?}", x.condition_number, x.start_condition_number, x.evaluations, x.elapsed),
        Err(e) => println!("error {e}"),
    }
}
