"""Python side of perception: rendering simulator views for training and evaluating the subject detector."""
