"""What every route shares: settings, the error handlers, middleware, metrics, dependencies
and the route classes."""
