BLADE_RUN = results(catalogue.FOLDERS["spread_blade"])
ROLLER_RUN = results(catalogue.FOLDERS["spread_roller"])


rule spread_blade:
    """One spreading run: the super-ellipse blade crosses the bed at V."""
    input:
        restart=f"{BED}/bed.restart",
        rigid=f"{BED}/bed.restart.rigid",
        bed_dump=f"{BED}/bed.dump",
        bed=f"{BED}/bed.json",
    output:
        **frames_output(BLADE_RUN),
        dump=f"{BLADE_RUN}/final.dump",
        summary=f"{BLADE_RUN}/run.json",
    log:
        lammps=f"{BLADE_RUN}/log.lammps",
        rule=results(f"logs/spread_blade/{catalogue.below_kind('spread_blade')}.log"),
    benchmark:
        results(f"benchmarks/spread_blade/{catalogue.below_kind('spread_blade')}.tsv")
    conda:
        "../envs/powderbed.yaml"
    threads: config["run"]["ranks_spreading"]
    resources:
        runtime=predicted_runtime("spread_blade", 2880),
        tasks=config["run"]["ranks_spreading"],
        mpi=MPI_LAUNCHER,
    params:
        code=code("spread_blade"),
        material=config["material"],
        contact=config["contact"],
        domain=scene_of("domain"),
        spreading=scene_of("spreading"),
        blade=config["blade"],
        run=SPREAD_RUN_SETTINGS,
        active_window=active_window(scene_of("analysis")),
        row=lambda w: {
            k: float(getattr(w, k)) for k in ("n_s", "a_s", "b_s", "velocity")
        },
    script:
        "../scripts/spread_blade.py"


rule spread_roller:
    """One spreading run: the counter-rotating roller crosses the bed at V."""
    input:
        restart=f"{BED}/bed.restart",
        rigid=f"{BED}/bed.restart.rigid",
        bed_dump=f"{BED}/bed.dump",
        bed=f"{BED}/bed.json",
    output:
        **frames_output(ROLLER_RUN),
        dump=f"{ROLLER_RUN}/final.dump",
        summary=f"{ROLLER_RUN}/run.json",
    log:
        lammps=f"{ROLLER_RUN}/log.lammps",
        rule=results(f"logs/spread_roller/{catalogue.below_kind('spread_roller')}.log"),
    benchmark:
        results(f"benchmarks/spread_roller/{catalogue.below_kind('spread_roller')}.tsv")
    conda:
        "../envs/powderbed.yaml"
    threads: config["run"]["ranks_spreading"]
    resources:
        runtime=predicted_runtime("spread_roller", 2880),
        tasks=config["run"]["ranks_spreading"],
        mpi=MPI_LAUNCHER,
    params:
        code=code("spread_roller"),
        material=config["material"],
        contact=config["contact"],
        domain=scene_of("domain"),
        spreading=scene_of("spreading"),
        roller=config["roller"],
        run=SPREAD_RUN_SETTINGS,
        active_window=active_window(scene_of("analysis")),
    script:
        "../scripts/spread_roller.py"


rule analyse_run:
    """phi_s (radical Voronoi) and epsilon (Eq. 11) of one spread bed."""
    input:
        **frames_input(f"{MAIN_SPREADING}/{{run}}"),
        dump=f"{MAIN_SPREADING}/{{run}}/final.dump",
        summary=f"{MAIN_SPREADING}/{{run}}/run.json",
        # the poured bed: how far the run slid it along the floor
        bed=f"{BED}/bed.dump",
    output:
        f"{MAIN_SPREADING}/{{run}}/metrics.json",
    log:
        results("logs/analyse_run/{mix}/seed{seed}/{run}.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("analyse_run"),
        diameter=config["material"]["sphere_diameter"],
        analysis=scene_of("analysis"),
        labels=lambda w: {"mix": w.mix, "seed": int(w.seed)},
    script:
        "../scripts/analyse_run.py"


rule snapshot:
    """A picture of one spread bed: the spheres from the side with the
    spreader where it stopped and the measurement box, and the surface's
    height from above."""
    input:
        dump=f"{MAIN_SPREADING}/{{run}}/final.dump",
        metrics=f"{MAIN_SPREADING}/{{run}}/metrics.json",
    output:
        report(
            f"{MAIN_SPREADING}/{{run}}/snapshot.png",
            caption="../report/snapshot.rst",
            category="Snapshots",
            subcategory="{mix}",
            labels={"seed": "{seed}", "run": "{run}"},
        ),
    log:
        results("logs/snapshot/{mix}/seed{seed}/{run}.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("snapshot"),
    script:
        "../scripts/snapshot.py"


rule heap_strip:
    """The run's frames (`run.snapshots`) as a strip of side views: the heap
    moving along the bed, the spreader where it was at each."""
    input:
        frames=f"{MAIN_SPREADING}/{{run}}/frames",
        dump=f"{MAIN_SPREADING}/{{run}}/final.dump",
        metrics=f"{MAIN_SPREADING}/{{run}}/metrics.json",
    output:
        report(
            f"{MAIN_SPREADING}/{{run}}/frames.png",
            caption="../report/frames.rst",
            category="Snapshots",
            subcategory="{mix} frames",
            labels={"seed": "{seed}", "run": "{run}"},
        ),
    log:
        results("logs/heap_strip/{mix}/seed{seed}/{run}.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("heap_strip"),
    script:
        "../scripts/heap_strip.py"


rule spreading_table:
    """Every run's parameters and bed quality in one table: the rod sweep and
    each replicate of the grain study."""
    input:
        spreading_metrics(),
    output:
        parquet=results("tables/spreading.parquet"),
        csv=report(
            results("tables/spreading.csv"),
            caption="../report/tables.rst",
            category="Tables",
        ),
    log:
        results("logs/spreading_table.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("spreading_table"),
    script:
        "../scripts/spreading_table.py"
