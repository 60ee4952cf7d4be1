# The scene study (`snakemake finite_size`, not in `all`): the same scripts
# as the rod sweep's, on beds of each of `finite_size.lengths` and `.floors`.


rule finite_size_bed:
    """A rod bed of a length and floor."""
    input:
        templates=rod_template_files(),
        stls=[],
    output:
        restart=f"{FINITE_SIZE_RUN}/bed.restart",
        rigid=f"{FINITE_SIZE_RUN}/bed.restart.rigid",
        dump=f"{FINITE_SIZE_RUN}/bed.dump",
        summary=f"{FINITE_SIZE_RUN}/bed.json",
    log:
        lammps=f"{FINITE_SIZE_RUN}/log.lammps",
        rule="results/logs/finite_size_bed/L{length}_{floor}_seed{seed}.log",
    # before other jobs: every spreading run waits on a bed, and Snakemake
    # otherwise picks the jobs with the larger inputs first (the runs)
    priority: 1
    conda:
        "../envs/powderbed.yaml"
    threads: config["run"]["ranks_bed"]
    resources:
        tasks=config["run"]["ranks_bed"],
        mpi=MPI_LAUNCHER,
        runtime=predicted_runtime(FINITE_SIZE_RUN, 720),
    params:
        code=code("rainfall_bed"),
        fractions=config["rods"]["fractions"],
        material=config["material"],
        contact=config["contact"],
        domain=finite_size_scene("domain"),
        bed=finite_size_scene("bed"),
        checkpoint_steps=config["run"]["checkpoint_steps"],
    script:
        "../scripts/rainfall_bed.py"


rule finite_size_spread:
    """One blade of the study on a length's and floor's bed (a dam's on the
    smooth floor's: the same pour)."""
    input:
        restart=finite_size_bed("bed.restart"),
        rigid=finite_size_bed("bed.restart.rigid"),
        bed_dump=finite_size_bed("bed.dump"),
        bed=finite_size_bed("bed.json"),
    output:
        frames=directory(f"{FINITE_SIZE_BLADE}/frames"),
        dump=f"{FINITE_SIZE_BLADE}/final.dump",
        summary=f"{FINITE_SIZE_BLADE}/run.json",
    log:
        lammps=f"{FINITE_SIZE_BLADE}/log.lammps",
        rule=f"results/logs/finite_size_spread/{FINITE_SIZE_BLADE.removeprefix('results/finite_size/')}.log",
    conda:
        "../envs/powderbed.yaml"
    threads: config["run"]["ranks_spreading"]
    resources:
        tasks=config["run"]["ranks_spreading"],
        mpi=MPI_LAUNCHER,
        runtime=predicted_runtime(FINITE_SIZE_BLADE, 2880),
    params:
        code=code("spread_blade"),
        material=config["material"],
        contact=config["contact"],
        domain=finite_size_scene("domain"),
        spreading=finite_size_scene("spreading"),
        blade=config["blade"],
        run={**RUN_SETTINGS, "snapshots": config["finite_size"]["frames"]},
        active_window=active_window(finite_size_scene("analysis")),
        row=lambda w: {
            k: float(getattr(w, k)) for k in ("n_s", "a_s", "b_s", "velocity")
        },
    script:
        "../scripts/spread_blade.py"


rule finite_size_analyse:
    """phi_s, epsilon, the layer packing, the floor slip and the heap (on the
    run's frames) of one run, in its scene's box."""
    input:
        dump=f"{FINITE_SIZE_BLADE}/final.dump",
        summary=f"{FINITE_SIZE_BLADE}/run.json",
        bed=finite_size_bed("bed.dump"),
        frames=f"{FINITE_SIZE_BLADE}/frames",
    output:
        f"{FINITE_SIZE_BLADE}/metrics.json",
    log:
        f"results/logs/finite_size_analyse/{FINITE_SIZE_BLADE.removeprefix('results/finite_size/')}.log",
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("analyse_run"),
        diameter=config["material"]["sphere_diameter"],
        analysis=finite_size_scene("analysis"),
        labels=lambda w: {
            "mix": "rods",
            "bed_length": float(w.length),
            "floor": w.floor,
            "bed_floor": bed_floor(config, float(w.length), w.floor),
            "seed": int(w.seed),
        },
    script:
        "../scripts/analyse_run.py"


rule finite_size_table:
    """Every blade on every scene over its beds: the measures and the
    contrasts with the straight edge, each scene against the reference
    (the longest bed on the reference floor), with 95 % intervals, the
    rule for the default scene applied to them, each floor that spreads
    another's pours (the dam) against it, and each other V against the
    study's first, both paired by bed."""
    input:
        expand(
            f"{FINITE_SIZE_RUN}/blade/{{params}}/metrics.json",
            length=[float(x) for x in config["finite_size"]["lengths"]],
            floor=list(config["finite_size"]["floors"]),
            seed=config["finite_size"]["seeds"],
            params=FINITE_SIZE_BLADES.instance_patterns,
        ),
    output:
        csv=report(
            "results/tables/finite_size.csv",
            caption="../report/finite_size.rst",
            category="Scene study",
        ),
        reference=report(
            "results/tables/finite_size_vs_reference.csv",
            caption="../report/finite_size.rst",
            category="Scene study",
        ),
        decision=report(
            "results/tables/finite_size_decision.csv",
            caption="../report/finite_size.rst",
            category="Scene study",
        ),
        same_pours=report(
            "results/tables/finite_size_same_pours.csv",
            caption="../report/finite_size.rst",
            category="Scene study",
        ),
        speed=report(
            "results/tables/finite_size_speed.csv",
            caption="../report/finite_size.rst",
            category="Scene study",
        ),
        runs="results/tables/finite_size_runs.parquet",
    log:
        "results/logs/finite_size_table.log",
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("finite_size_table"),
        reference=reference_scene(config),
        velocity=float(config["finite_size"]["velocities"][0]),
    script:
        "../scripts/finite_size_table.py"


rule finite_size_figure:
    """phi_s, the layer's solid height and the floor slip against the bed's
    length, per floor, blade and V."""
    input:
        "results/tables/finite_size.csv",
    output:
        report(
            "results/figures/finite_size.png",
            caption="../report/finite_size.rst",
            category="Scene study",
        ),
    log:
        "results/logs/finite_size_figure.log",
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("finite_size_figure"),
        diameter=config["material"]["sphere_diameter"],
    script:
        "../scripts/finite_size_figure.py"


rule finite_size:
    """The scene study (not part of `all`)."""
    input:
        "results/tables/finite_size.csv",
        "results/tables/finite_size_vs_reference.csv",
        "results/tables/finite_size_decision.csv",
        "results/figures/finite_size.png",
