"""Request and response models of the service, one module per route family; what they
share (the base model, units, trajectory, motor limits, error body) is in :mod:`.common`."""
