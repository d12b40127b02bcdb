"""Walk planners: footsteps and a ZMP reference in, a :class:`~zmpq.walk_plan.WalkPlan` out."""
