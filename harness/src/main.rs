fn main() {
    let task = limbic_harness::tasks::load("cartpole").unwrap();
    let rows = limbic_harness::bench::run(&task, false);
    limbic_harness::bench::print_table(&rows);
}
