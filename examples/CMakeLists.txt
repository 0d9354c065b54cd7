# Example programs (see README: Use it as a library).
