# The bed of a setting that changes it (timestep, domain, settling): the
# main job's rule on the setting's config, on as many ranks as a run, so that
# the costs of beds and runs compare as core-seconds.
use rule rainfall_bed as tradeoff_bed with:
    input:
        templates=rod_template_files(),
        stls=[],
    output:
        restart=f"{TRADEOFF_RUN}/bed.restart",
        rigid=f"{TRADEOFF_RUN}/bed.restart.rigid",
        dump=f"{TRADEOFF_RUN}/bed.dump",
        summary=f"{TRADEOFF_RUN}/bed.json",
    log:
        lammps=f"{TRADEOFF_RUN}/log.lammps",
        rule=results("logs/tradeoff_bed/{setting}_seed{seed}.log"),
    benchmark:
        results("benchmarks/tradeoff_bed/{setting}_seed{seed}.tsv")
    threads: config["run"]["ranks_spreading"]
    resources:
        tasks=config["run"]["ranks_spreading"],
        mpi=MPI_LAUNCHER,
        runtime=predicted_runtime("tradeoff_bed", 720),
    params:
        fractions=config["rods"]["fractions"],
        contact=tradeoff_scene("contact"),
        domain=tradeoff_scene("domain"),
        bed=lambda w: scene(setting_config(config, w.setting), "rods", w.seed)["bed"],


# The reference blade run on a setting's bed, with its blade.
use rule spread_blade as tradeoff_spread with:
    input:
        unpack(tradeoff_bed),
    output:
        dump=f"{TRADEOFF_SPREAD}/final.dump",
        summary=f"{TRADEOFF_SPREAD}/run.json",
    log:
        lammps=f"{TRADEOFF_SPREAD}/log.lammps",
        rule=results("logs/tradeoff_spread/{setting}_seed{seed}.log"),
    benchmark:
        results("benchmarks/tradeoff_spread/{setting}_seed{seed}.tsv")
    resources:
        tasks=config["run"]["ranks_spreading"],
        mpi=MPI_LAUNCHER,
        runtime=predicted_runtime("tradeoff_spread", 2880),
    params:
        contact=tradeoff_scene("contact"),
        domain=tradeoff_scene("domain"),
        spreading=config["spreading"],
        blade=tradeoff_scene("blade"),
        run=RUN_SETTINGS,
        active_window=active_window(tradeoff_scene("analysis")),
        row=TRADEOFF["case"],


# phi_s and epsilon of a setting's run (or of the reference run, in a
# setting's measurement box).
use rule analyse_run as tradeoff_analyse with:
    input:
        unpack(tradeoff_spread),
    output:
        f"{TRADEOFF_RUN}/metrics.json",
    log:
        results("logs/tradeoff_analyse/{setting}_seed{seed}.log"),
    params:
        analysis=tradeoff_scene("analysis"),
        labels=lambda w: {"setting": w.setting, "seed": int(w.seed)},


rule tradeoff_msa:
    """The MSA knob on the first grain: spheres per grain against the volume
    and inertia errors of their union, per S_F."""
    input:
        grain_stl_path(GRAINS[0]),
    output:
        results("tradeoff/msa.json"),
    log:
        results("logs/tradeoff_msa.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("tradeoff_msa"),
        cells=config["grains"]["cells"],
        density=config["material"]["density"],
        smoothing=TRADEOFF["smoothing"],
        radii=config["grains"]["radii"],
    script:
        "../scripts/tradeoff_msa.py"


rule tradeoff_table:
    """Cost and accuracy of every setting against the reference."""
    input:
        metrics=expand(
            f"{TRADEOFF_RUN}/metrics.json",
            setting=TRADEOFF_SETTINGS,
            seed=TRADEOFF["seeds"],
        ),
        beds=expand(
            f"{TRADEOFF_RUN}/bed.json",
            setting=sorted({bed_of(TRADEOFF, s) for s in TRADEOFF_SETTINGS}),
            seed=TRADEOFF["seeds"],
        ),
        msa=results("tradeoff/msa.json"),
    output:
        parquet=results("tables/tradeoff.parquet"),
        csv=report(
            results("tables/tradeoff.csv"),
            caption="../report/tradeoff.rst",
            category="Speed and accuracy",
        ),
    log:
        results("logs/tradeoff_table.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("tradeoff_table"),
        tradeoff=TRADEOFF,
    script:
        "../scripts/tradeoff_table.py"


rule tradeoff_figure:
    """Accuracy against cost, one curve per knob."""
    input:
        results("tables/tradeoff.parquet"),
    output:
        report(
            results("figures/tradeoff.png"),
            caption="../report/tradeoff.rst",
            category="Speed and accuracy",
        ),
    log:
        results("logs/tradeoff_figure.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("tradeoff_figure"),
    script:
        "../scripts/tradeoff_figure.py"


rule tradeoff:
    """The speed-accuracy trade of every fidelity knob (not part of `all`)."""
    input:
        results("tables/tradeoff.parquet"),
        results("figures/tradeoff.png"),
