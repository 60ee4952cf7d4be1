rule rainfall_bed:
    """Rain a particle mix (rods, or grains 1-6 in equal numbers) onto the
    bottom wall and settle it; one bed per mix and seed serves every
    spreading run on it."""
    input:
        unpack(bed_inputs),
    output:
        restart=f"{BED}/bed.restart",
        rigid=f"{BED}/bed.restart.rigid",
        dump=f"{BED}/bed.dump",
        summary=f"{BED}/bed.json",
    log:
        lammps=f"{BED}/log.lammps",
        rule=results("logs/rainfall_bed/{mix}_seed{seed}.log"),
    benchmark:
        results("benchmarks/rainfall_bed/{mix}_seed{seed}.tsv")
    # before other jobs: every spreading run waits on a bed, and Snakemake
    # otherwise picks the jobs with the larger inputs first (the runs)
    priority: 1
    conda:
        "../envs/powderbed.yaml"
    threads: config["run"]["ranks_bed"]
    resources:
        runtime=predicted_runtime("rainfall_bed", 720),
        tasks=config["run"]["ranks_bed"],
        mpi=MPI_LAUNCHER,
    params:
        code=code("rainfall_bed"),
        fractions=bed_fractions,
        material=config["material"],
        contact=config["contact"],
        domain=scene_of("domain"),
        bed=scene_of("bed"),
        checkpoint_steps=config["run"]["checkpoint_steps"],
    script:
        "../scripts/rainfall_bed.py"


rule bed_snapshot:
    """A picture of one poured bed, from the side and from above."""
    input:
        dump=f"{BED}/bed.dump",
        summary=f"{BED}/bed.json",
    output:
        report(
            f"{BED}/bed.png",
            caption="../report/bed.rst",
            category="Snapshots",
            subcategory="beds",
            labels={"mix": "{mix}", "seed": "{seed}"},
        ),
    log:
        results("logs/bed_snapshot/{mix}_seed{seed}.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("bed_snapshot"),
        diameter=config["material"]["sphere_diameter"],
        label=lambda w: f"{w.mix} bed seed {w.seed}",
    script:
        "../scripts/bed_snapshot.py"
