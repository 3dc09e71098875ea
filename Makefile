# quadlab — the two commands a new user needs: `make demo` and `make test`.
# MuJoCo 3.17.0 is fetched from the official PyPI wheel into .mujoco/lib on first use.

CARGO ?= cargo
MUJOCO_LIB := .mujoco/lib/libmujoco.so.3.17.0
DEMO_OUT ?= runs

.PHONY: all mujoco build demo test bench lint clean ablation critic critic-lr envelope fuzz horizon-long contact latency envelope-contact

all: build

$(MUJOCO_LIB):
	bash scripts/fetch-mujoco.sh

mujoco: $(MUJOCO_LIB)

build: $(MUJOCO_LIB)
	$(CARGO) build --release

demo: build
	$(CARGO) run --release --quiet -- run trot --out $(DEMO_OUT)/trot
	@echo
	@echo "summary:   $(DEMO_OUT)/trot/summary.json"
	@echo "recording: $(DEMO_OUT)/trot/recording.rrd"
	@echo "open it:   rerun $(DEMO_OUT)/trot/recording.rrd   (viewer: pip install rerun-sdk==0.36.3)"

test: $(MUJOCO_LIB)
	$(CARGO) test --release

bench: build
	$(CARGO) run --release --quiet -- bench
	$(CARGO) bench

# The MPC-vs-RQL ablation (7 variants × 5 horizons × 2 plants × 10 seeds; about a minute on
# 2 cores) and its claims report: runs/studies/ablation/{aggregate.csv,report.md,*.png}.
ablation: build
	$(CARGO) run --release --quiet -- study studies/ablation.toml --out $(DEMO_OUT)/studies/ablation
	python3 scripts/ablation_report.py $(DEMO_OUT)/studies/ablation

# Live learning (each critic model) vs a frozen critic under mismatch (45 variants × 4
# horizons × 10 seeds, about three minutes on 2 cores): runs/studies/critic/{aggregate.csv,report.md,*.png}.
critic: build
	$(CARGO) run --release --quiet -- study studies/critic.toml --out $(DEMO_OUT)/studies/critic
	python3 scripts/critic_report.py $(DEMO_OUT)/studies/critic

# The locomotion envelope: completed fraction and last-5-s tracking vs commanded speed,
# push and terrain (100 variants × 10 seeds, ≈ 100 s; scripts/envelope_study.py writes the
# study file): runs/studies/envelope/report.md.
envelope: build
	$(CARGO) run --release --quiet -- study studies/envelope.toml --out $(DEMO_OUT)/studies/envelope
	python3 scripts/envelope_report.py $(DEMO_OUT)/studies/envelope

# The envelope with measured contact, the swing feed-forward and the swing lead
# (scripts/envelope_study.py --contact; 1500 cases, ≈ 4 min): runs/studies/envelope_contact/report.md.
envelope-contact: build
	$(CARGO) run --release --quiet -- study studies/envelope_contact.toml --out $(DEMO_OUT)/studies/envelope_contact
	python3 scripts/envelope_report.py $(DEMO_OUT)/studies/envelope_contact

# The full and mlp critics' Adam step size (6 variants × 3 horizons × 3 step sizes × 10
# seeds, under a minute): runs/studies/critic_lr/report.md.
critic-lr: build
	$(CARGO) run --release --quiet -- study studies/critic_lr.toml --out $(DEMO_OUT)/studies/critic_lr
	python3 scripts/critic_lr_report.py $(DEMO_OUT)/studies/critic_lr

# Every horizon works: MPC and the frozen 3x critic, N = 2..40, 0.5/1.0/1.5 m/s, 10 seeds
# (540 cases, about three minutes on one core): runs/studies/horizon_long/aggregate.csv.
horizon-long: build
	$(CARGO) run --release --quiet -- study studies/horizon_long.toml --out $(DEMO_OUT)/studies/horizon_long

# Measured contact vs the gait clock, swing lead 0 / kd/kp, flat and 8/12 cm steps, 10 seeds
# (120 cases, about ten seconds): runs/studies/contact/aggregate.csv.
contact: build
	$(CARGO) run --release --quiet -- study studies/contact.toml --out $(DEMO_OUT)/studies/contact

# Delay compensation: 0/10/20/30 ms of latency, compensated or not, MPC and the frozen 3x
# critic, 10 seeds (140 cases, about twenty seconds): runs/studies/latency/aggregate.csv.
latency: build
	$(CARGO) run --release --quiet -- study studies/latency.toml --out $(DEMO_OUT)/studies/latency

# In-process fuzzing of scenario texts, --set overrides, study files and MJCF mutations
# (tests/all/fuzz.rs); QUADLAB_FUZZ_INPUTS sets the count (default 1,000,000).
fuzz: $(MUJOCO_LIB)
	$(CARGO) test --release --test all fuzz_many -- --ignored --nocapture

lint: $(MUJOCO_LIB)
	$(CARGO) fmt --check
	$(CARGO) clippy --release --all-targets -- -D warnings

clean:
	$(CARGO) clean
