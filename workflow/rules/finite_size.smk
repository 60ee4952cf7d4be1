# The finite-size study (`snakemake finite_size`, not in `all`): the same
# scripts as the rod sweep's, on beds scaled by `finite_size.scales`.


rule finite_size_bed:
    """A rod bed of a scale's domain."""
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
        rule="results/logs/finite_size_bed/x{scale}_seed{seed}.log",
    conda:
        "../envs/powderbed.yaml"
    threads: config["run"]["ranks_bed"]
    resources:
        tasks=config["run"]["ranks_bed"],
        mpi=MPI_LAUNCHER,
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
    """One blade of the study on a scale's bed."""
    input:
        restart=f"{FINITE_SIZE_RUN}/bed.restart",
        rigid=f"{FINITE_SIZE_RUN}/bed.restart.rigid",
        bed_dump=f"{FINITE_SIZE_RUN}/bed.dump",
        bed=f"{FINITE_SIZE_RUN}/bed.json",
    output:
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
    params:
        code=code("spread_blade"),
        material=config["material"],
        contact=config["contact"],
        domain=finite_size_scene("domain"),
        spreading=finite_size_scene("spreading"),
        blade=config["blade"],
        run=RUN_SETTINGS,
        active_window=active_window(finite_size_scene("analysis")),
        row=lambda w: {
            k: float(getattr(w, k)) for k in ("n_s", "a_s", "b_s", "velocity")
        },
    script:
        "../scripts/spread_blade.py"


rule finite_size_analyse:
    """phi_s, epsilon and the layer packing of one run, in its scale's box."""
    input:
        dump=f"{FINITE_SIZE_BLADE}/final.dump",
        summary=f"{FINITE_SIZE_BLADE}/run.json",
        bed=f"{FINITE_SIZE_RUN}/bed.dump",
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
        labels=lambda w: {"mix": "rods", "scale": float(w.scale), "seed": int(w.seed)},
    script:
        "../scripts/analyse_run.py"


rule finite_size_table:
    """Every blade at every scale over its beds: the measures and the
    contrasts with the straight edge, with 95 % intervals."""
    input:
        expand(
            f"{FINITE_SIZE_RUN}/blade/{{params}}/metrics.json",
            scale=[float(s) for s in config["finite_size"]["scales"]],
            seed=config["finite_size"]["seeds"],
            params=FINITE_SIZE_BLADES.instance_patterns,
        ),
    output:
        csv=report(
            "results/tables/finite_size.csv",
            caption="../report/finite_size.rst",
            category="Finite size",
        ),
        runs="results/tables/finite_size_runs.parquet",
    log:
        "results/logs/finite_size_table.log",
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("finite_size_table"),
        domain=config["domain"],
    script:
        "../scripts/finite_size_table.py"


rule finite_size_figure:
    """phi_s and the layer packing against the bed's length, per blade and V."""
    input:
        "results/tables/finite_size.csv",
    output:
        report(
            "results/figures/finite_size.png",
            caption="../report/finite_size.rst",
            category="Finite size",
        ),
    log:
        "results/logs/finite_size_figure.log",
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("finite_size_figure"),
    script:
        "../scripts/finite_size_figure.py"


rule finite_size:
    """The blade contrasts against the bed's size (not part of `all`)."""
    input:
        "results/tables/finite_size.csv",
        "results/figures/finite_size.png",
