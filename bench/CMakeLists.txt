# One benchmark program per folder; bench/X/Y_bench.cc measures X/Y.cc.
corridor_add_bench_dir(bench_core_models bench/core/models corridor_models)
corridor_add_bench_dir(bench_core_plant bench/core/plant corridor_mission)
corridor_add_bench_dir(bench_core_solver bench/core/solver corridor_solver)
corridor_add_bench_dir(bench_reports bench/reports corridor_reports)
corridor_add_bench_dir(bench_dispersions bench/dispersions corridor_dispersions)
corridor_add_bench_dir(bench_montecarlo bench/montecarlo corridor_montecarlo)
corridor_add_bench_dir(bench_core_scp bench/core/scp corridor_scp)
corridor_add_bench_dir(bench_core_guidance bench/core/guidance corridor_guidance corridor_montecarlo)
