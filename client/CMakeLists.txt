# client/: the desktop app. Filled in by the client issue.
