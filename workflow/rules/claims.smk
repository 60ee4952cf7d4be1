# The paper's Fig. 6 claims (`snakemake paper_claims`, not in `all`): the
# claims' blades on the scene study's beds of the default's bed length, the
# claims answered on the objective (powderbed.claims).


rule paper_claims_table:
    """Each claim of the config's `paper_claims.claims` answered on
    `analysis.objective`: its comparisons paired by bed with Holm's
    adjustment over the claim, its verdict, and how far each blade's bottom
    runs over the box."""
    input:
        CLAIM_METRICS,
    output:
        claims=report(
            results("tables/paper_claims.csv"),
            caption="../report/paper_claims.rst",
            category="Paper's claims",
        ),
        contrasts=report(
            results("tables/paper_claims_contrasts.csv"),
            caption="../report/paper_claims.rst",
            category="Paper's claims",
        ),
    log:
        results("logs/paper_claims.log"),
    conda:
        "../envs/powderbed.yaml"
    params:
        code=code("paper_claims"),
        claims=config["paper_claims"]["claims"],
        objective=config["analysis"]["objective"],
        straight_edge=straight_edge(config),
        velocity=float(config["paper_claims"]["velocity"]),
        bound=config["paper_claims"]["same_bound"],
        box_length=CLAIM_BOX_LENGTH,
    script:
        "../scripts/paper_claims.py"


rule paper_claims:
    """The paper's claims (not part of `all`)."""
    input:
        rules.paper_claims_table.output,
