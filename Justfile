# Short names for cargo xtask commands (`just` is optional: cargo xtask is the real entry point).

# Reproduce the design report into target/reproduce/
reproduce:
    cargo xtask reproduce

# All tests
test:
    cargo test --workspace

# What CI runs
ci:
    bash .ci/run

# Lints
lint:
    cargo fmt --all -- --check
    cargo clippy --workspace --all-targets -- -D warnings

# Criterion benchmarks (short measurement)
bench:
    cargo bench --workspace -- --warm-up-time 1 --measurement-time 3

# Forward kinematics of the report's worked example
fk:
    cargo xtask fk --chain fixtures/report_chain.json --q "0,60,0,0,60,0,0" --deg --json

# Monte Carlo workspace of the default robot
workspace:
    cargo xtask workspace --samples 30000 --seed 1 --out target/workspace --json

# The free robot walks on its own (issue 10): 10 s with figures, push test
walk-balanced:
    cargo xtask walk --seconds 10 --push-test --out target/walk-balanced --json

# Pushes at 24 moments over a stride, 30 N.s both ways (issue 22's protocol)
walk-pushes:
    cargo xtask walk --seconds 10 --push-random 24 --push-ns 30

# One tuning stage in less than half the standard's time (issue 26): half the swarm, 18 iterations, the
# particles starting near the start set (docs/performance.md, "Tuning"); ROBOT a robot file
tune-fast ROBOT="fixtures/robot.json":
    cargo xtask walk --robot {{ROBOT}} --tune --tune-particles 16 --tune-iterations 18 --tune-init-spread 0.1 --out target/tune-fast

# Regenerate the default walker from its recipe, stage by stage, and compare it bit for bit
# with fixtures/walk/balanced.json (issue 22; about 5 min on 2 cores)
walk-regenerate recipe="fixtures/walk/recipes/default.json":
    cargo xtask walk --tune --recipe {{recipe}} --out target/recipe

# The controller on its sensors alone (issue 23)
walk-sensors:
    cargo xtask walk --seconds 10 --estimator sensors --json

# Robustness table of the free walk (docs/walking.md)
walk-robustness:
    cargo xtask walk --mode balanced --seconds 10 --robustness

# Design sweep: thigh x shank length, workspace and sizing (docs/sweeps.md)
sweep:
    cargo xtask sweep --spec fixtures/sweeps/legs.json --out target/sweep/legs

# Co-design: per design of legs x trunk mass, the motors its own walk needs (about 1.5 min; docs/sweeps.md)
sweep-codesign:
    cargo xtask sweep --spec fixtures/sweeps/codesign.json --out target/sweep/codesign

# Issue 22's user robots: tune each committed variant from the default set, then walk it 60 s with 24 pushes of 30 N·s (about 12 min; docs/walking.md)
tune-variants:
    for v in trunk_plus15 trunk_minus15 shank_plus5 shank_minus5; do \
        cargo xtask walk --robot fixtures/robots/$v.json --tune --out target/variants/$v && \
        cargo xtask walk --robot fixtures/robots/$v.json --params target/variants/$v/balanced.json \
            --seconds 60 --push-random 24 --push-ns 30 --json > target/variants/$v/check.json || exit 1; \
    done
