// implemented later in issue 2
